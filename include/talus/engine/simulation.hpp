#pragma once
// simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>: a DEM system composed from
// compile-time policies. Each template parameter is constrained by its area's concept, so a wrong
// policy is reported at the user's alias, naming the concept it does not model.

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

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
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
                                                        " differs from material count " + std::to_string(materials_.size()));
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
    /// Default: every 100 steps, 0.5. One check costs about 0.2 of a step (20,000 discs), so 0.2 %.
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
        return engine::health_problem(particles_, std::span<const contact_entry>(contacts_), axes_, boundary_, dt_, steps_,
                                      time_, max_overlap_fraction_);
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
    run_state export_run_state() const {
        run_state s{dt_, start_time_, history_time_, steps_, {}, {}, {}, {}, {}};
        if constexpr (has_history) {
            for (std::size_t k = 0; k < contacts_.size(); ++k)
                if (!is_fresh(history_[k])) {
                    s.pair_first.push_back(contacts_[k].i);
                    s.pair_second.push_back(contacts_[k].j);
                    s.pair_history.push_back(history_[k]);
                }
            for (std::size_t k = 0; k < wall_history_.size(); ++k)
                if (!is_fresh(wall_history_[k])) {
                    s.wall_slot.push_back(k);
                    s.wall_history.push_back(wall_history_[k]);
                }
        }
        return s;
    }
    /// Continues a run: call after initialize(s.dt, s.start_time) with the saved particles (the
    /// integrator and driver state are restored by the caller). Checks sizes, ranges and order.
    void import_run_state(const run_state& s) {
        if (!initialized_) throw invalid_parameter("run state", "initialize(dt) must be called first");
        if (s.dt != dt_ || s.start_time != start_time_) throw invalid_parameter("run state", "dt or start time differs from initialize()");
        const std::size_t n = particles_.size(), slots = n * boundary_.wall_count();
        if (s.pair_first.size() != s.pair_history.size() || s.pair_second.size() != s.pair_history.size() ||
            s.wall_slot.size() != s.wall_history.size())
            throw invalid_parameter("run state", "history keys and values differ in length");
        if (!has_history && (!s.pair_history.empty() || !s.wall_history.empty()))
            throw invalid_parameter("run state", "contact history given for a memoryless contact law");
        for (std::size_t k = 0; k < s.pair_first.size(); ++k) {
            if (s.pair_first[k] >= s.pair_second[k] || s.pair_second[k] >= n)
                throw invalid_parameter("run state", "pair (" + std::to_string(s.pair_first[k]) + ", " +
                                                         std::to_string(s.pair_second[k]) + ") out of range");
            if (k && (s.pair_first[k - 1] > s.pair_first[k] ||
                      (s.pair_first[k - 1] == s.pair_first[k] && s.pair_second[k - 1] >= s.pair_second[k])))
                throw invalid_parameter("run state", "pairs not sorted by (i, j)");
        }
        for (std::size_t k = 0; k < s.wall_slot.size(); ++k)
            if (s.wall_slot[k] >= slots || (k && s.wall_slot[k - 1] >= s.wall_slot[k]))
                throw invalid_parameter("run state", "wall history slot out of range or unsorted");
        steps_ = s.steps;
        time_ = start_time_ + static_cast<double>(steps_) * dt_;
        history_time_ = s.history_time;
        contacts_.clear();
        for (std::size_t k = 0; k < s.pair_first.size(); ++k)  // keys only: the next build merges them
            contacts_.push_back({s.pair_first[k], s.pair_second[k], pair_cache{}});
        if constexpr (has_history) {
            history_ = s.pair_history;
            wall_history_.assign(slots, history_type{});
            for (std::size_t k = 0; k < s.wall_slot.size(); ++k) wall_history_[s.wall_slot[k]] = s.wall_history[k];
        }
        built_ = false;
    }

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
    void evaluate_predicted_forces(double t, Update&& update) {
        if (wall_cache_.size() != particles_.size() || predicted_.position.size() != particles_.size() ||
            predicted_.velocity.size() != particles_.size() || predicted_.angular_velocity.size() != particles_.size())
            throw invalid_parameter("particles", "count changed since initialize(); call initialize() again");
#if defined(__SSE2__)
        const bool swap_after = double_buffered() && !std::is_same_v<std::decay_t<Update>, no_update>;
        if constexpr (packed_kernel && requires {
                          neighbors_.needs_rebuild_in(predicted_.position, axes_, std::size_t{}, std::size_t{});
                      }) {
            if (threads_ > 1 && built_ && !particles_.empty() &&
                neighbors_.needs_rebuild_in(predicted_.position, axes_, 0, 0).has_value()) {
                if (axes_.any()) step_region<true>(t, update);
                else step_region<false>(t, update);
                if (swap_after) swap_predicted();
                return;
            }
        }
#endif
        {
            position_loan lent(particles_.position, predicted_.position);
            if (!built_ || needs_rebuild()) rebuild_contacts();
        }
        compute_forces(t, {predicted_.position, predicted_.velocity, predicted_.angular_velocity}, update);
        if (swap_after) swap_predicted();
    }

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
        std::uint32_t j;          ///< wall_body for a wall (then arm_j = 0)
        std::uint64_t key;        ///< (i, j) or (i, wall slot): the same contact in the next step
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
    void evaluate_normal_forces(double t) {
        static_assert(Space::dim == 2 && std::is_same_v<angular, double>,
                      "evaluate_normal_forces: implemented for 2D spaces");
        if (wall_cache_.size() != particles_.size())
            throw invalid_parameter("particles", "count changed since initialize(); call initialize() again");
        if (!built_ || needs_rebuild()) rebuild_contacts();
        (void)t;
        auto& p = particles_;
        const std::size_t n = p.size();
        for (std::size_t i = 0; i < n; ++i) {
            p.force[i] = p.mass[i] * gravity_;
            p.torque[i] = 0.0;
        }
        // Room for every candidate (the buffer only grows: no per-step allocation or zeroing).
        const std::size_t bound = contacts_.size() + wall_candidates_.size() * boundary_.wall_count();
        if (frames_.size() < bound) frames_.resize(bound);
        contact_frame* out = frames_.data();
        std::size_t count = 0;
        const double* x = p.position[0].data();
        const double* v = p.velocity[0].data();
        const double* rad = p.radius.data();
        double* f = p.force[0].data();
        const double period = axes_.length[0];
        const bool periodic = axes_.any();
        for (const contact_entry& c : contacts_) {
            const std::size_t i = c.i, j = c.j;
            double dx = x[2 * j] - x[2 * i];
            const double dy = x[2 * j + 1] - x[2 * i + 1];
            if (periodic) dx -= period * std::nearbyint(dx / period);
            const double reach = rad[i] + rad[j], dist2 = dx * dx + dy * dy;
            if (!(dist2 < reach * reach)) continue;
            const double dist = std::sqrt(dist2), inv = 1.0 / dist;
            const double nx = dx * inv, ny = dy * inv, overlap = reach - dist;
            const double vn = (v[2 * i] - v[2 * j]) * nx + (v[2 * i + 1] - v[2 * j + 1]) * ny;
            const double fn = Contact::normal::force(c.cache.normal, overlap, vn);
            f[2 * i] -= fn * nx, f[2 * i + 1] -= fn * ny;
            f[2 * j] += fn * nx, f[2 * j + 1] += fn * ny;
            out[count++] = {c.i, c.j, (std::uint64_t{c.i} << 32) | c.j, -ny, nx, rad[i] - 0.5 * overlap,
                            rad[j] - 0.5 * overlap, fn, c.cache.tangential};
        }
        pair_frames_ = count;
        for (const std::uint32_t i : wall_candidates_) {
            boundary_.for_each_wall_contact(p.position[i], p.radius[i], [&](std::size_t w, double overlap, const vector& nw) {
                const double vn = p.velocity[i].dot(nw);
                const double fn = Contact::normal::force(wall_cache_[i].normal, overlap, vn);
                p.force[i] -= fn * nw;
                out[count++] = {i, wall_body, (std::uint64_t{i} << 32) | w, -nw.y(), nw.x(), p.radius[i] - 0.5 * overlap,
                                0.0, fn, wall_cache_[i].tangential};
            });
        }
        frame_count_ = count;
    }
    /// The touching contacts of the last evaluate_normal_forces(); the first pair_frame_count()
    /// are pairs, the rest walls.
    std::span<const contact_frame> contact_frames() const noexcept { return {frames_.data(), frame_count_}; }
    std::size_t pair_frame_count() const noexcept { return pair_frames_; }

    // --- diagnostics ---------------------------------------------------------------------
    double kinetic_energy() const {
        double e = 0.0;
        for (std::size_t i = 0; i < particles_.size(); ++i) e += particles_.kinetic_energy(i);
        return e;
    }
    /// -sum m g . x (zero at the origin).
    double gravitational_energy() const {
        double e = 0.0;
        for (std::size_t i = 0; i < particles_.size(); ++i) e -= particles_.mass[i] * gravity_.dot(particles_.position[i]);
        return e;
    }
    /// Elastic energy stored in all pair and wall contacts.
    double elastic_energy() const {
        double e = 0.0;
        const auto& p = particles_;
        for (const auto& c : contacts_) {
            vector d = p.position[c.j] - p.position[c.i];
            axes_.minimum_image(d);
            const double overlap = p.radius[c.i] + p.radius[c.j] - d.norm();
            if (overlap > 0.0) e += Contact::normal::elastic_energy(c.cache.normal, overlap);
        }
        for (std::size_t i = 0; i < p.size(); ++i)
            boundary_.for_each_wall_contact(p.position[i], p.radius[i], [&](std::size_t, double overlap, const vector&) {
                e += Contact::normal::elastic_energy(wall_cache_[i].normal, overlap);
            });
        return e;
    }
    /// Number of pairs currently overlapping.
    std::size_t touching_pairs() const {
        std::size_t count = 0;
        for (const auto& c : contacts_) {
            vector d = particles_.position[c.j] - particles_.position[c.i];
            axes_.minimum_image(d);
            const double reach = particles_.radius[c.i] + particles_.radius[c.j];
            if (d.squaredNorm() < reach * reach) ++count;
        }
        return count;
    }

    /// The force on body 1 and the torques on bodies 1 and 2 of one contact. `normal` is the unit
    /// vector from 1 to 2 (for a wall: from the particle towards the wall, r2 = 0, v2 = w2 = 0).
    struct pair_result {
        vector force;
        angular torque_first;
        angular torque_second;
    };
    static pair_result pair_force(const pair_cache& cache, const vector& normal, double overlap, double r1, double r2,
                                  const vector& v1, const vector& v2, const angular& w1, const angular& w2,
                                  const history_type& h, double history_dt, history_type* h_out) {
        // Arms to the contact point in the middle of the overlap: arm1 + arm2 = the centre
        // distance, so the tangential force pair exerts no net torque (angular momentum is kept).
        const vector arm1 = (r1 - 0.5 * overlap) * normal;
        const vector arm2 = (r2 - 0.5 * overlap) * normal;
        // Velocity of the contact point of 1 relative to that of 2, rotation included.
        const vector v_rel = v1 - v2 + cross(w1, arm1) + cross(w2, arm2);
        const double v_n = v_rel.dot(normal);  // > 0: approaching, overlap growing
        const double f_n = Contact::normal::force(cache.normal, overlap, v_n);
        const vector v_t = v_rel - v_n * normal;
        history_type scratch{};
        const vector f_t =
            Contact::tangential::force(cache.tangential, f_n, v_t, normal, h, history_dt, h_out ? *h_out : scratch);
        return {vector(f_t - f_n * normal), cross(arm1, f_t), cross(arm2, f_t)};
    }

private:
    pair_cache make_pair_cache(std::size_t i, std::size_t j) const {
        const auto& p = particles_;
        const double ri = p.radius[i], rj = p.radius[j];
        const double mi = p.mass[i], mj = p.mass[j];
        const auto a = p.material[i], b = p.material[j];
        return Contact::make_cache({materials_[a], materials_[b], ri * rj / (ri + rj), mi * mj / (mi + mj)},
                                   interactions_(a, b));
    }

    void build_wall_caches() {
        const auto w = boundary_.wall_material();
        wall_cache_.resize(particles_.size());
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            const auto m = particles_.material[i];
            wall_cache_[i] = Contact::make_cache({materials_[m], materials_[w], particles_.radius[i], particles_.mass[i]},
                                                 interactions_(m, w));
        }
    }

    bool needs_rebuild() const {
        if constexpr (requires { neighbors_.needs_rebuild(particles_, axes_, threads_); }) {
            return neighbors_.needs_rebuild(particles_, axes_, threads_);
        } else {
            return neighbors_.needs_rebuild(particles_, axes_);
        }
    }

    void rebuild_contacts() {
        neighbors_.build(particles_, axes_);
        const auto pairs = neighbors_.pairs();
        std::vector<contact_entry> fresh;
        fresh.reserve(pairs.size());
        std::vector<history_type> carried;
        if constexpr (has_history) carried.assign(pairs.size(), history_type{});
        std::size_t old = 0;
        for (std::size_t k = 0; k < pairs.size(); ++k) {
            const auto q = pairs[k];
            fresh.push_back({q.i, q.j, make_pair_cache(q.i, q.j)});
            if constexpr (has_history) {
                // Both lists are sorted by (i, j): merge to carry history over.
                while (old < contacts_.size() &&
                       (contacts_[old].i < q.i || (contacts_[old].i == q.i && contacts_[old].j < q.j)))
                    ++old;
                if (old < contacts_.size() && contacts_[old].i == q.i && contacts_[old].j == q.j) carried[k] = history_[old];
            }
        }
        contacts_.swap(fresh);
        if constexpr (has_history) {
            history_.swap(carried);
            pending_.assign(contacts_.size(), history_type{});
        }
        find_wall_candidates();
        if (threads_ > 1) {
            if constexpr (packed_kernel)
                partition_.build(std::span<const contact_entry>(contacts_), particles_.size(),
                                 std::span<const std::uint32_t>(wall_candidates_), static_cast<std::size_t>(threads_));
            else
                incidence_.build(std::span<const contact_entry>(contacts_), particles_.size());
        }
        built_ = true;
    }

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

    template <class Update>
    void compute_forces(double t, const kinematics_view& kin, const Update& update) {
        const double history_dt = t - history_time_;
#if defined(__SSE2__)
        if constexpr (packed_kernel) {
            if (threads_ > 1 && !particles_.empty()) {
                if (axes_.any()) owned_range_forces<true>(history_dt, kin, update);
                else owned_range_forces<false>(history_dt, kin, update);
                return;
            }
        }
#endif
        auto& p = particles_;
        const auto n = static_cast<std::ptrdiff_t>(p.size());
TALUS_PARALLEL_FOR(threads_)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            p.force[i] = p.mass[i] * gravity_;
            p.torque[i] = angular_zero<angular>();
        }
        if (axes_.any()) {
            add_pair_forces<true>(history_dt, kin);
        } else {
            add_pair_forces<false>(history_dt, kin);
        }
        add_wall_forces(history_dt, kin);
        if constexpr (!std::is_same_v<Update, no_update>) update(0, particles_.size(), threads_);
    }

    template <bool Periodic>
    void add_pair_forces(double history_dt, const kinematics_view& kin) {
        if constexpr (Space::dim == 2) {
            add_pair_forces_2d<Periodic>(history_dt, kin);
        } else {
            auto& p = particles_;
            for (std::size_t k = 0; k < contacts_.size(); ++k) {
                const auto& c = contacts_[k];
                vector d = kin.position[c.j] - kin.position[c.i];
                if constexpr (Periodic) axes_.minimum_image(d);
                const double reach = p.radius[c.i] + p.radius[c.j];
                const double dist2 = d.squaredNorm();
                if (dist2 >= reach * reach) {
                    if constexpr (has_history) pending_[k] = history_type{};
                    continue;
                }
                const double dist = std::sqrt(dist2);
                const vector normal = d / dist;
                history_type* h_out = nullptr;
                if constexpr (has_history) h_out = &pending_[k];
                const auto [f, torque_i, torque_j] =
                    pair_force(c.cache, normal, reach - dist, p.radius[c.i], p.radius[c.j], kin.velocity[c.i],
                               kin.velocity[c.j], kin.angular_velocity[c.i], kin.angular_velocity[c.j],
                               has_history ? history_[k] : history_type{}, history_dt, h_out);
                p.force[c.i] += f;
                p.force[c.j] -= f;
                p.torque[c.i] += torque_i;
                p.torque[c.j] += torque_j;
            }
        }
    }

    using flat_2d = contact::kernels::flat_2d;
    flat_2d view_2d(const kinematics_view& kin) {
        auto& p = particles_;
        return {kin.position[0].data(), kin.velocity[0].data(), kin.angular_velocity.data(), p.radius.data(),
                p.force[0].data(), p.torque.data(), axes_.length[0]};
    }

    /// One 2D contact: the same physics as pair_force on flat arrays. Returns false when the pair
    /// does not touch; otherwise the force on i and the torques on i and j. Kept in packed
    /// Eigen form throughout: mixing scalar and packed halves costs store-forwarding stalls.
    template <bool Periodic>
    [[gnu::always_inline]] inline bool contact_2d(const flat_2d& a, std::size_t k, double history_dt,
                                                  Eigen::Vector2d& force_i, double& torque_i, double& torque_j) {
        using V = Eigen::Vector2d;
        const contact_entry& c = contacts_[k];
        const std::size_t i = c.i, j = c.j;
        V d = V::Map(a.x + 2 * j) - V::Map(a.x + 2 * i);
        if constexpr (Periodic) d.x() -= a.period * std::nearbyint(d.x() / a.period);
        const double ri = a.rad[i], rj = a.rad[j];
        const double reach = ri + rj;
        const double dist2 = d.squaredNorm();
        if (dist2 >= reach * reach) {
            if constexpr (has_history) pending_[k] = history_type{};
            return false;
        }
        const double dist = std::sqrt(dist2);
        const V n = d * (1.0 / dist);
        const double overlap = reach - dist;
        // Arms to the middle of the overlap (as pair_force).
        const double arm_i = ri - 0.5 * overlap, arm_j = rj - 0.5 * overlap;
        // Contact-point velocity of i relative to j: v_i - v_j + w_i x (arm_i n) + w_j x (arm_j n).
        const double spin = a.w[i] * arm_i + a.w[j] * arm_j;
        const V v_rel = V::Map(a.v + 2 * i) - V::Map(a.v + 2 * j) + spin * V(-n.y(), n.x());
        const double vn = v_rel.dot(n);
        const double fn = Contact::normal::force(c.cache.normal, overlap, vn);
        const V vt = v_rel - vn * n;
        history_type scratch{};
        history_type* h_out = &scratch;
        if constexpr (has_history) h_out = &pending_[k];
        const V ft = Contact::tangential::force(c.cache.tangential, fn, vt, n,
                                                has_history ? history_[k] : history_type{}, history_dt, *h_out);
        force_i = ft - fn * n;
        const double n_cross_ft = n.x() * ft.y() - n.y() * ft.x();
        torque_i = arm_i * n_cross_ft;
        torque_j = arm_j * n_cross_ft;
        return true;
    }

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
    std::size_t packed_contacts(const flat_2d& a, std::size_t begin, std::size_t end, const std::uint32_t* index = nullptr,
                                std::size_t j_end = 0) const {
        return kernel::template contacts<Periodic, Output>(contacts_.data(), a, begin, end, index, j_end);
    }
#endif

    /// 2D pair forces. One thread: scatter, with the force on i kept in registers over its run of
    /// pairs (pairs are sorted by i). Several threads (laws without the packed kernel): each
    /// contact's result goes to a buffer, then every particle sums its contacts in increasing
    /// contact index — the very order of the scatter, so the bits do not depend on the thread count.
    template <bool Periodic>
    void add_pair_forces_2d(double history_dt, const kinematics_view& kin) {
        if (particles_.empty()) return;
        const flat_2d a = view_2d(kin);
        const std::size_t count = contacts_.size();
#if defined(__SSE2__)
        if constexpr (packed_kernel) {
            if (threads_ <= 1) {
                // When many candidates do not touch (a creeping bed: a quarter), batches: first
                // the touching ones, then those through the packed kernel; in a settled bed (a
                // tenth) filtering costs more than it saves. Skipped pairs would add exact zeros,
                // so the choice, made from the last evaluation, does not change any bit.
                if (touching_fraction_ > 0.85) {
                    const std::size_t touched = packed_contacts<Periodic, packed_output::scatter>(a, 0, count);
                    touching_fraction_ = static_cast<double>(touched) / static_cast<double>(count);
                    return;
                }
                std::size_t touched = 0;
                std::uint32_t touching[packed_chunk];
                for (std::size_t begin = 0; begin < count; begin += packed_chunk) {
                    const std::size_t end = std::min(begin + packed_chunk, count);
                    const std::size_t m = touching_contacts<Periodic>(a, begin, end, touching);
                    packed_contacts<Periodic, packed_output::scatter>(a, 0, m, touching);
                    touched += m;
                }
                touching_fraction_ = static_cast<double>(touched) / static_cast<double>(count);
                return;
            }
            // Several threads: compute_forces goes to owned_range_forces instead.
        }
#endif
        if (threads_ <= 1) {
            std::size_t k = 0;
            while (k < count) {
                const std::size_t i = contacts_[k].i;
                Eigen::Vector2d fi = Eigen::Vector2d::Map(a.f + 2 * i);
                double tqi = a.tq[i];
                for (; k < count && contacts_[k].i == i; ++k) {
                    Eigen::Vector2d fk;
                    double ti, tj;
                    if (!contact_2d<Periodic>(a, k, history_dt, fk, ti, tj)) continue;
                    const std::size_t j = contacts_[k].j;
                    fi += fk;
                    Eigen::Vector2d::Map(a.f + 2 * j) -= fk;
                    tqi += ti;
                    a.tq[j] += tj;
                }
                Eigen::Vector2d::Map(a.f + 2 * i) = fi;
                a.tq[i] = tqi;
            }
            return;
        }
        pair_buffer_.resize(4 * count);
        touching_.resize(count);
        double* buffer = pair_buffer_.data();
        std::uint8_t* touching = touching_.data();
        const auto signed_count = static_cast<std::ptrdiff_t>(count);
TALUS_PARALLEL_FOR(threads_)
        for (std::ptrdiff_t k = 0; k < signed_count; ++k) {
            double* out = buffer + 4 * k;
            Eigen::Vector2d fk;
            touching[k] = contact_2d<Periodic>(a, static_cast<std::size_t>(k), history_dt, fk, out[2], out[3]);
            out[0] = fk.x();
            out[1] = fk.y();
        }
        gather_pairs(a, buffer, touching);
    }

    /// Threaded pair forces, second half: every particle sums its contacts' buffered results in
    /// increasing contact index (the order of the serial scatter). `touching` null: all count.
    void gather_pairs(const flat_2d& a, const double* buffer, const std::uint8_t* touching) {
        const auto n = static_cast<std::ptrdiff_t>(particles_.size());
        const std::uint32_t* start = incidence_.start.data();
        const std::uint32_t* incident = incidence_.incident.data();
TALUS_PARALLEL_FOR(threads_)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            double fx = a.f[2 * i], fy = a.f[2 * i + 1], tq = a.tq[i];
            for (std::uint32_t m = start[i]; m < start[i + 1]; ++m) {
                const std::uint32_t k = incident[m] >> 1;
                if (touching && !touching[k]) continue;
                const double* out = buffer + 4 * static_cast<std::size_t>(k);
                if (incident[m] & 1u) {  // i is the second body of contact k
                    fx -= out[0];
                    fy -= out[1];
                    tq += out[3];
                } else {
                    fx += out[0];
                    fy += out[1];
                    tq += out[2];
                }
            }
            a.f[2 * i] = fx;
            a.f[2 * i + 1] = fy;
            a.tq[i] = tq;
        }
    }

#if defined(__SSE2__)
    /// Several threads, the packed kernel: the particles are cut into contiguous ranges, one per
    /// thread, with about equal work. A range's thread resets its particles' forces, adds the
    /// shares of the contacts that reach into it from earlier ranges (j here, i before: their
    /// indices precede all of this range's contacts), scatters its own contacts (i here; j's share
    /// only when j is here too) and adds its wall contacts. So every particle's sum takes its terms
    /// in increasing contact index, the order of the one-thread scatter: the same bits. A contact
    /// that crosses ranges is evaluated twice (once for each side); no buffer, no barrier.
    /// evaluate_predicted_forces(t, update) on several threads in one parallel region: the skin
    /// check per range, a barrier, the rebuild (one thread) when any range moved too far, then
    /// owned_range_forces' work. Same decisions and sums as the separate passes: same bits.
    template <bool Periodic, class Update>
    void step_region(double t, const Update& update) {
        const double history_dt = t - history_time_;
        const kinematics_view kin{predicted_.position, predicted_.velocity, predicted_.angular_velocity};
        const flat_2d a = view_2d(kin);  // the loan swaps buffers and back: the pointers stay valid
        const std::size_t ranges = partition_.ranges();
        partition_.moved.assign(ranges, 0);
        std::exception_ptr failure;
TALUS_PARALLEL(threads_)
        {
            const auto stride = static_cast<std::size_t>(thread_count());
            const auto own = static_cast<std::size_t>(thread_index());
            for (std::size_t r = own; r < ranges; r += stride)
                partition_.moved[r] = *neighbors_.needs_rebuild_in(predicted_.position, axes_, partition_.particle[r],
                                                               partition_.particle[r + 1]);
            TALUS_BARRIER
            bool moved = false;
            for (const std::uint8_t m : partition_.moved) moved = moved || m;
            if (moved) {
                TALUS_SINGLE
                {
                    try {
                        position_loan lent(particles_.position, predicted_.position);
                        rebuild_contacts();
                    } catch (...) {
                        failure = std::current_exception();
                    }
                }  // implicit barrier: every thread sees the new contacts and ranges
            }
            if (!failure) {
                for (std::size_t r = own; r < ranges; r += stride) range_forces<Periodic>(a, history_dt, kin, r);
                if constexpr (!std::is_same_v<Update, no_update>) {
                    // The update writes the spare prediction buffer, which no range reads: it
                    // starts as soon as its own range's forces are complete.
                    if (!double_buffered()) {
                        TALUS_BARRIER
                    }
                    for (std::size_t r = own; r < ranges; r += stride)
                        update(partition_.particle[r], partition_.particle[r + 1], 1);
                }
            }
        }
        if (failure) std::rethrow_exception(failure);
    }

    /// Then, after a barrier, update() on each range by the same thread (its forces are warm).
    template <bool Periodic, class Update>
    void owned_range_forces(double history_dt, const kinematics_view& kin, const Update& update) {
        const flat_2d a = view_2d(kin);
        const std::size_t ranges = partition_.ranges();
TALUS_PARALLEL(threads_)
        {
            const auto stride = static_cast<std::size_t>(thread_count());
            const auto own = static_cast<std::size_t>(thread_index());
            for (std::size_t r = own; r < ranges; r += stride) range_forces<Periodic>(a, history_dt, kin, r);
            if constexpr (!std::is_same_v<Update, no_update>) {
                if (!double_buffered()) {
                    TALUS_BARRIER
                }
                for (std::size_t r = own; r < ranges; r += stride) update(partition_.particle[r], partition_.particle[r + 1], 1);
            }
        }
    }

    template <bool Periodic>
    void range_forces(const flat_2d& a, double history_dt, const kinematics_view& kin, std::size_t r) {
        auto& p = particles_;
        const std::size_t first = partition_.particle[r], last = partition_.particle[r + 1];
        for (std::size_t i = first; i < last; ++i) {
            p.force[i] = p.mass[i] * gravity_;
            p.torque[i] = angular_zero<angular>();
        }
        packed_contacts<Periodic, packed_output::scatter_second>(a, partition_.incoming_start[r], partition_.incoming_start[r + 1],
                                                                  partition_.incoming.data());
        const std::size_t begin = partition_.contact[r], end = partition_.contact[r + 1];
        std::size_t touched = 0;
        if (partition_.touching[r] > 0.85) {  // as add_pair_forces_2d: filter only when many do not touch
            touched = packed_contacts<Periodic, packed_output::scatter_own>(a, begin, end, nullptr, last);
        } else {
            std::uint32_t touching[packed_chunk];
            for (std::size_t from = begin; from < end; from += packed_chunk) {
                const std::size_t to = std::min(from + packed_chunk, end);
                const std::size_t m = touching_contacts<Periodic>(a, from, to, touching);
                packed_contacts<Periodic, packed_output::scatter_own>(a, 0, m, touching, last);
                touched += m;
            }
        }
        partition_.touching[r] = end > begin ? static_cast<double>(touched) / static_cast<double>(end - begin) : 1.0;
        add_wall_forces(history_dt, kin, partition_.wall[r], partition_.wall[r + 1]);
    }
#endif

    void add_wall_forces(double history_dt, const kinematics_view& kin) {
        if constexpr (has_history) wall_pending_.assign(particles_.size() * boundary_.wall_count(), history_type{});
        add_wall_forces(history_dt, kin, 0, wall_candidates_.size());
    }
    /// Wall forces of wall_candidates_[first, last).
    void add_wall_forces(double history_dt, const kinematics_view& kin, std::size_t first, std::size_t last) {
        auto& p = particles_;
        const std::size_t walls = boundary_.wall_count();
        for (std::size_t m = first; m < last; ++m) {
            const std::uint32_t i = wall_candidates_[m];
            boundary_.for_each_wall_contact(kin.position[i], p.radius[i], [&](std::size_t w, double overlap, const vector& n) {
                history_type* h_out = nullptr;
                if constexpr (has_history) h_out = &wall_pending_[i * walls + w];
                const auto r = pair_force(wall_cache_[i], n, overlap, p.radius[i], 0.0, kin.velocity[i], vector::Zero(),
                                          kin.angular_velocity[i], angular_zero<angular>(),
                                          has_history ? wall_history_[i * walls + w] : history_type{}, history_dt, h_out);
                p.force[i] += r.force;
                p.torque[i] += r.torque_first;
            });
        }
    }

    /// Particles within a skin of a wall at the last build: only they can touch one before the
    /// next build (no particle moves more than skin / 2 in between).
    void find_wall_candidates() {
        wall_candidates_.clear();
        const double skin = neighbors_.skin();
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            bool near = false;
            boundary_.for_each_wall_contact(particles_.position[i], particles_.radius[i] + skin,
                                            [&](std::size_t, double, const vector&) { near = true; });
            if (near) wall_candidates_.push_back(static_cast<std::uint32_t>(i));
        }
    }

    static bool is_fresh(const history_type& h) {
        const history_type fresh{};
        return std::memcmp(&h, &fresh, sizeof h) == 0;
    }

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
