#pragma once
// simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>: a DEM system composed from
// compile-time policies. Each template parameter is constrained by its area's concept, so a wrong
// policy is reported at the user's alias, naming the concept it does not model.
// Here: configuration, state, stepping and the interface integrators drive. The work is defined
// by concern in the headers included at the end: contact_list.hpp (candidate contacts),
// contact_pass.hpp and range_pass.hpp (force passes), diagnostics.hpp, run_state.hpp.

#include <talus/boundary/concepts.hpp>
#include <talus/contact/concepts.hpp>
#include <talus/contact/kernels/kernel.hpp>
#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/core/material.hpp>
#include <talus/core/parallel.hpp>
#include <talus/core/particles.hpp>
#include <talus/drive/concepts.hpp>
#include <talus/engine/health.hpp>
#include <talus/engine/thread_partition.hpp>
#include <talus/integrate/concepts.hpp>
#include <talus/neighbor/concepts.hpp>
#include <talus/neighbor/verlet_list.hpp>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace talus {

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor = neighbor::verlet_list>
    requires integrate::integrator_for<Integrator, Contact>
class simulation {
public:
    using space_type = Space;
    using vector = typename Space::vector;
    using angular = typename Space::angular;
    using contact_type = Contact;
    using integrator_type = Integrator;
    using boundary_type = Boundary;
    using driver_type = Driver;
    using neighbor_type = Neighbor;
    using pair_parameters = typename Contact::pair_parameters;
    using pair_cache = typename Contact::pair_cache;
    using history_type = typename Contact::template history<vector>;
    static constexpr bool has_history = Contact::has_history;

    /// A candidate contact from the neighbour list with its precomputed law constants.
    struct contact_entry {
        std::uint32_t i;
        std::uint32_t j;
        pair_cache cache;
    };

    simulation() = default;
    simulation(std::vector<material> materials, pair_table<pair_parameters> interactions, Boundary boundary = {},
               Driver driver = {}, Neighbor neighbors = {})
        : materials_(std::move(materials)),
          interactions_(std::move(interactions)),
          boundary_(std::move(boundary)),
          driver_(std::move(driver)),
          neighbors_(std::move(neighbors)) {}

    // --- configuration: edit, then call initialize() ---------------------------------------
    particle_set<Space>& particles() noexcept { return particles_; }
    const particle_set<Space>& particles() const noexcept { return particles_; }
    std::vector<material>& materials() noexcept { return materials_; }
    const std::vector<material>& materials() const noexcept { return materials_; }
    pair_table<pair_parameters>& interactions() noexcept { return interactions_; }
    const pair_table<pair_parameters>& interactions() const noexcept { return interactions_; }
    Boundary& boundary() noexcept { return boundary_; }
    const Boundary& boundary() const noexcept { return boundary_; }
    Driver& driver() noexcept { return driver_; }
    const Driver& driver() const noexcept { return driver_; }
    Integrator& integrator() noexcept { return integrator_; }
    const Integrator& integrator() const noexcept { return integrator_; }
    Neighbor& neighbors() noexcept { return neighbors_; }
    const Neighbor& neighbors() const noexcept { return neighbors_; }
    /// Worker threads for force evaluation and integration (OpenMP; 1 without it). Results are
    /// bit-identical for every thread count.
    void set_threads(int threads) {
        if (threads < 1) throw invalid_parameter("threads", "must be at least 1");
        threads_ = threads;
        built_ = false;
    }
    int threads() const noexcept { return threads_; }
    vector& gravity() noexcept { return gravity_; }
    const vector& gravity() const noexcept { return gravity_; }

    /// Validates the set-up, binds the driver, builds contacts and primes the integrator.
    /// Call after adding particles or changing materials, state or the time step.
    void initialize(double dt, double start_time = 0.0) {
        require_positive("dt", dt);
        require_finite("start_time", start_time);
        if (materials_.empty()) throw invalid_parameter("materials", "at least one material is required");
        for (const auto& m : materials_) m.validate();
        if (interactions_.size() != materials_.size())
            throw invalid_parameter("interactions", "pair table size " + std::to_string(interactions_.size()) +
                                                        " differs from material count " +
                                                        std::to_string(materials_.size()));
        if (boundary_.wall_material() >= materials_.size())
            throw invalid_parameter("wall material", "index out of range");
        for (std::size_t i = 0; i < particles_.size(); ++i)
            if (particles_.material[i] >= materials_.size())
                throw invalid_parameter("particle material", "index " + std::to_string(particles_.material[i]) +
                                                                 " of particle " + std::to_string(i) + " out of range");
        dt_ = dt;
        start_time_ = start_time;
        time_ = start_time;
        history_time_ = start_time;
        steps_ = 0;
        axes_ = boundary_.periodicity();
        driver_.bind(particles_, start_time);
        build_wall_caches();
        contacts_.clear();
        history_.clear();
        wall_history_.assign(has_history ? particles_.size() * boundary_.wall_count() : 0, history_type{});
        built_ = false;
        integrator_.initialize(*this, time_, dt_);
        initialized_ = true;
    }

    /// One time step.
    void step() {
        if (!initialized_) throw invalid_parameter("simulation", "initialize(dt) must be called before step()");
        integrator_.step(*this, time_, dt_);
        ++steps_;
        time_ = start_time_ + static_cast<double>(steps_) * dt_;
        if (health_interval_ != 0 && steps_ % health_interval_ == 0) check_health();
    }
    void run(std::uint64_t steps) {
        for (std::uint64_t s = 0; s < steps; ++s) step();
    }

    double time() const noexcept { return time_; }
    double dt() const noexcept { return dt_; }
    std::uint64_t step_count() const noexcept { return steps_; }
    periodic_axes periodicity() const noexcept { return axes_; }
    std::span<const contact_entry> contacts() const noexcept { return contacts_; }
    /// Committed contact history, parallel to contacts() (empty for memoryless laws).
    std::span<const history_type> contact_history() const noexcept { return history_; }

    // --- blow-up detection ----------------------------------------------------------------
    /// step() calls check_health() every `interval` steps (0: only on demand). Failures: a
    /// non-finite state; an overlap beyond `max_overlap_fraction` of the smaller radius (pairs) or
    /// of the radius (walls); a particle moving more than that fraction of its radius per step.
    /// Default: every 100 steps (a small share of the run time: docs/performance.md), 0.5.
    void set_health_check(std::uint64_t interval, double max_overlap_fraction = 0.5) {
        require_positive("max overlap fraction", max_overlap_fraction);
        health_interval_ = interval;
        max_overlap_fraction_ = max_overlap_fraction;
    }
    std::uint64_t health_check_interval() const noexcept { return health_interval_; }
    double max_overlap_fraction() const noexcept { return max_overlap_fraction_; }

    /// The first problem found, as one line naming the step, the time, the particle (id and
    /// index) and what is wrong; empty when the state is finite and no overlap exceeds the bound.
    std::string health_problem() const {
        return engine::health_problem(particles_, std::span<const contact_entry>(contacts_), axes_, boundary_, dt_,
                                      steps_, time_, max_overlap_fraction_);
    }
    /// Throws talus::simulation_failure with health_problem() when there is one.
    void check_health() const {
        if (std::string problem = health_problem(); !problem.empty()) throw simulation_failure(problem);
    }

    // --- checkpoint support (io/checkpoint.hpp) --------------------------------------------
    /// What a run needs beyond the particles, the integrator's and the driver's state to continue
    /// bit-identically. Pair history is keyed by particle pair (sorted by (i, j)) and holds only
    /// entries that differ from a fresh history: a rebuild carries them by key, and since
    /// non-touching candidates contribute nothing, when the list is rebuilt does not change the sums.
    struct run_state {
        double dt = 0.0, start_time = 0.0, history_time = 0.0;
        std::uint64_t steps = 0;
        std::vector<std::uint32_t> pair_first, pair_second;
        std::vector<history_type> pair_history;
        std::vector<std::uint64_t> wall_slot;  ///< particle index * wall_count() + wall
        std::vector<history_type> wall_history;
    };
    run_state export_run_state() const;
    /// Continues a run: call after initialize(s.dt, s.start_time) with the saved particles (the
    /// integrator and driver state are restored by the caller). Checks sizes, ranges and order.
    void import_run_state(const run_state& s);

    // --- DemSystem interface (used by integrators) -----------------------------------------
    void evaluate_forces(double t) {
        if (wall_cache_.size() != particles_.size())
            throw invalid_parameter("particles", "count changed since initialize(); call initialize() again");
        if (!built_ || needs_rebuild()) rebuild_contacts();
        compute_forces(t, {particles_.position, particles_.velocity, particles_.angular_velocity}, no_update{});
    }
    /// Arrays a predictor-corrector fills with the state it wants forces at (evaluate_predicted_forces).
    integrate::predicted_kinematics<Space>& predicted() noexcept { return predicted_; }
    /// Where the integrator's pass writes the next step's prediction. On several threads a second
    /// buffer, swapped in after the pass: a range's pass then need not wait for the other ranges
    /// to finish reading the current prediction (one barrier less per step).
    integrate::predicted_kinematics<Space>& next_predicted() {
        if (!double_buffered()) return predicted_;
        predicted_spare_.resize(particles_.size());
        return predicted_spare_;
    }
    /// evaluate_forces(t) at the kinematics in predicted(); the particles' own state is not read
    /// (it stays the corrected state of the last step, for observers).
    void evaluate_predicted_forces(double t) { evaluate_predicted_forces(t, no_update{}); }
    /// As evaluate_predicted_forces(t), then update(first, last, threads) for particles
    /// [first, last) (the integrator's pass over particles whose forces are complete), inside the
    /// same parallel region when several threads evaluate forces: one region per step, not two.
    /// update may read and write only its particles' state and the predicted arrays at them; it
    /// runs after every thread has finished reading the predicted arrays.
    template <class Update>
    void evaluate_predicted_forces(double t, Update&& update);

    void end_step(double t) {
        if constexpr (has_history) {
            history_.swap(pending_);
            wall_history_.swap(wall_pending_);
        }
        history_time_ = t;
    }

    // --- implicit tangential forces (integrate::verlet_implicit_friction) ------------------
    /// A touching contact as evaluate_normal_forces() leaves it for an integrator that solves the
    /// tangential force itself (2D). The slip speed of the contact point of i relative to j along
    /// the unit tangent t = (-n_y, n_x) is (v_i - v_j) . t + w_i arm_i + w_j arm_j; an impulse J
    /// along t changes v_i by J t / m_i, v_j by -J t / m_j and the spins by arm J / I.
    struct contact_frame {
        std::uint32_t i;
        std::uint32_t j;    ///< wall_body for a wall (then arm_j = 0)
        std::uint64_t key;  ///< (i, j) or (i, wall slot): the same contact in the next step
        double tangent_x, tangent_y;
        double arm_i, arm_j;
        double normal_force;
        typename Contact::tangential::pair_cache tangential;
    };
    static constexpr std::uint32_t wall_body = 0xffffffffu;

    /// As evaluate_forces(t), but without the tangential force: gravity and the normal forces of
    /// pairs and walls (no torque: normal forces are central), at the particles' state. The
    /// touching contacts go to contact_frames(): pairs in (i, j) order, then walls in (i, slot)
    /// order. One thread (the integrator's solve that follows is serial too).
    void evaluate_normal_forces(double t);
    /// The touching contacts of the last evaluate_normal_forces(); the first pair_frame_count()
    /// are pairs, the rest walls.
    std::span<const contact_frame> contact_frames() const noexcept { return {frames_.data(), frame_count_}; }
    std::size_t pair_frame_count() const noexcept { return pair_frames_; }

    // --- diagnostics ---------------------------------------------------------------------
    double kinetic_energy() const;
    /// -sum m g . x (zero at the origin).
    double gravitational_energy() const;
    /// Elastic energy stored in all pair and wall contacts.
    double elastic_energy() const;
    /// Number of pairs currently overlapping.
    std::size_t touching_pairs() const;

    /// The force on body 1 and the torques on bodies 1 and 2 of one contact. `normal` is the unit
    /// vector from 1 to 2 (for a wall: from the particle towards the wall, r2 = 0, v2 = w2 = 0).
    struct pair_result {
        vector force;
        angular torque_first;
        angular torque_second;
    };
    static pair_result pair_force(const pair_cache& cache, const vector& normal, double overlap, double r1, double r2,
                                  const vector& v1, const vector& v2, const angular& w1, const angular& w2,
                                  const history_type& h, double history_dt, history_type* h_out);

private:
    /// The integrator's pass writes a spare prediction buffer (next_predicted()) when the
    /// packed kernel runs on several threads.
    bool double_buffered() const noexcept { return packed_kernel && threads_ > 1; }
    void swap_predicted() noexcept {
        predicted_.position.swap(predicted_spare_.position);
        predicted_.velocity.swap(predicted_spare_.velocity);
        predicted_.angular_velocity.swap(predicted_spare_.angular_velocity);
    }

    /// The kinematics a force evaluation reads (the particles' or the predicted arrays).
    struct kinematics_view {
        const std::vector<vector>& position;
        const std::vector<vector>& velocity;
        const std::vector<angular>& angular_velocity;
    };

    /// The neighbour search reads particles().position: lend it the predicted positions.
    struct position_loan {
        std::vector<vector>& a;
        std::vector<vector>& b;
        position_loan(std::vector<vector>& x, std::vector<vector>& y) : a(x), b(y) { a.swap(b); }
        ~position_loan() { a.swap(b); }
    };

    struct no_update {
        void operator()(std::size_t, std::size_t, int) const noexcept {}
    };

    using flat_2d = contact::kernels::flat_2d;
    flat_2d view_2d(const kinematics_view& kin);

    /// The contact model's kernel (contact::kernel_of): a packed 2D kernel evaluates several
    /// contacts per instruction; every other model goes through contact_2d, one at a time.
    using kernel = contact::kernel_of<Contact>;
#if defined(__SSE2__)
    static constexpr bool packed_kernel = Space::dim == 2 && !has_history && contact::kernels::packed_2d_kernel<kernel>;
#else
    static constexpr bool packed_kernel = false;
#endif
    static constexpr std::size_t packed_chunk = contact::kernels::packed_chunk;
    using packed_output = contact::kernels::packed_output;
#if defined(__SSE2__)
    template <bool Periodic>
    [[gnu::always_inline]] inline std::size_t touching_contacts(const flat_2d& a, std::size_t from, std::size_t to,
                                                                std::uint32_t* touching) const {
        return contact::kernels::touching_contacts<Periodic>(contacts_.data(), a, from, to, touching);
    }
    template <bool Periodic, packed_output Output>
    std::size_t packed_contacts(const flat_2d& a, std::size_t begin, std::size_t end,
                                const std::uint32_t* index = nullptr, std::size_t j_end = 0) const {
        return kernel::template contacts<Periodic, Output>(contacts_.data(), a, begin, end, index, j_end);
    }
#endif

    // The candidate contacts (contact_list.hpp).
    bool needs_rebuild() const;
    pair_cache make_pair_cache(std::size_t i, std::size_t j) const;
    void build_wall_caches();
    void rebuild_contacts();
    void find_wall_candidates();

    // The force passes (contact_pass.hpp).
    template <class Update>
    void compute_forces(double t, const kinematics_view& kin, const Update& update);
    template <bool Periodic>
    void add_pair_forces(double history_dt, const kinematics_view& kin);
    template <bool Periodic>
    void add_pair_forces_2d(double history_dt, const kinematics_view& kin);
    void gather_pairs(const flat_2d& a, const double* buffer, const std::uint8_t* touching);
    template <bool Periodic>
    [[gnu::always_inline]] inline bool contact_2d(const flat_2d& a, std::size_t k, double history_dt,
                                                  Eigen::Vector2d& force_i, double& torque_i, double& torque_j);
    void add_wall_forces(double history_dt, const kinematics_view& kin);
    void add_wall_forces(double history_dt, const kinematics_view& kin, std::size_t first, std::size_t last);
#if defined(__SSE2__)
    // The packed kernel on several threads (range_pass.hpp).
    template <bool Periodic, class Update>
    void step_region(double t, const Update& update);
    template <bool Periodic, class Update>
    void owned_range_forces(double history_dt, const kinematics_view& kin, const Update& update);
    template <bool Periodic>
    void range_forces(const flat_2d& a, double history_dt, const kinematics_view& kin, std::size_t r);
#endif

    static bool is_fresh(const history_type& h);  // run_state.hpp

    particle_set<Space> particles_;
    std::vector<material> materials_;
    pair_table<pair_parameters> interactions_;
    Boundary boundary_{};
    Driver driver_{};
    Integrator integrator_{};
    Neighbor neighbors_{};
    vector gravity_ = gravity_default();

    integrate::predicted_kinematics<Space> predicted_;
    integrate::predicted_kinematics<Space> predicted_spare_;  ///< next_predicted() on several threads
    std::vector<contact_entry> contacts_;
    std::vector<contact_frame> frames_;  ///< evaluate_normal_forces: the touching contacts
    std::size_t pair_frames_ = 0, frame_count_ = 0;
    std::vector<history_type> history_, pending_;
    std::vector<history_type> wall_history_, wall_pending_;
    std::vector<pair_cache> wall_cache_;
    std::vector<std::uint32_t> wall_candidates_;
    std::vector<double> pair_buffer_;
    double touching_fraction_ = 0.0;  ///< touching / candidate pairs at the last 1-thread evaluation
    std::vector<std::uint8_t> touching_;
    engine::contact_incidence incidence_;  ///< the buffered gather (kernels other than packed)
    engine::thread_partition partition_;   ///< owned_range_forces (the packed kernel on several threads)
    int threads_ = 1;
    periodic_axes axes_{};
    double dt_ = 0.0, start_time_ = 0.0, time_ = 0.0, history_time_ = 0.0;
    std::uint64_t steps_ = 0;
    std::uint64_t health_interval_ = 100;
    double max_overlap_fraction_ = 0.5;
    bool built_ = false;
    bool initialized_ = false;

    static vector gravity_default() {
        vector g = vector::Zero();
        g[1] = -9.81;
        return g;
    }
};

}  // namespace talus

#include <talus/engine/contact_list.hpp>
#include <talus/engine/contact_pass.hpp>
#include <talus/engine/diagnostics.hpp>
#include <talus/engine/range_pass.hpp>
#include <talus/engine/run_state.hpp>
