// The cavity model's closed forms against the paper's numbers, and the g_c estimator on synthetic
// sweeps with a known threshold.
#include "intruder_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace talus::intruder;

TEST_CASE("cavity model: the paper's f_c, A_min and the phi implied by g_c") {
    const cavity_parameters p;  // D = 0.06 m, g = 9.81, M = 0.113 kg, alpha = 2, epsilon = 1/2
    CHECK(critical_frequency(p) == doctest::Approx(9.04).epsilon(1e-3));            // paper: 9.04 Hz
    CHECK(minimal_amplitude(p) == doctest::Approx(0.542).epsilon(1e-3));            // paper: 0.54 m/s
    CHECK(mobilising_force_from(120.0, p) == doctest::Approx(3.39).epsilon(1e-3));  // paper: phi ~ 3 N
    CHECK(critical_acceleration({0.06, 9.81, 0.113, 2.0, 0.5, mobilising_force_from(120.0, p)}) ==
          doctest::Approx(120.0));
    // The dimensionless groups at their thresholds.
    CHECK(gamma_number(critical_frequency(p), p) == doctest::Approx(0.25));
    CHECK(omega_number(minimal_amplitude(p), p) == doctest::Approx(1.0));
    cavity_parameters q = p;
    q.mobilising_force = mobilising_force_from(120.0, p);
    CHECK(lambda_number(120.0 / (2 * std::numbers::pi * 5.0), 5.0, q) == doctest::Approx(4.0 / (0.5 * 0.5)));
    // f_c ~ D^{-1/2}: doubling D lowers it by sqrt 2; A_min rises by sqrt 2; both ignore M.
    cavity_parameters big = p;
    big.intruder_diameter *= 2;
    big.intruder_mass *= 8;
    CHECK(critical_frequency(big) == doctest::Approx(critical_frequency(p) / std::sqrt(2.0)));
    CHECK(minimal_amplitude(big) == doctest::Approx(minimal_amplitude(p) * std::sqrt(2.0)));
    // g_c ~ 1/M.
    cavity_parameters heavy = p;
    heavy.intruder_mass *= 4;
    CHECK(critical_acceleration(heavy) == doctest::Approx(critical_acceleration(p) / 4));
    // The verdicts of the paper's phase diagram corners.
    CHECK(predict(2.0, 2.5, 120.0, p).may_rise);
    CHECK_FALSE(predict(2.0, 2.5, 120.0, p).may_sink);   // A omega = 31 m/s^2
    CHECK_FALSE(predict(0.5, 2.5, 120.0, p).may_rise);   // below A_min
    CHECK_FALSE(predict(4.0, 20.0, 120.0, p).may_rise);  // above f_c
    CHECK(predict(4.0, 20.0, 120.0, p).may_sink);        // A omega = 503 m/s^2
}

TEST_CASE("g_c estimator recovers a known threshold with an honest uncertainty") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double truth : {60.0, 120.0, 300.0}) {
        std::vector<rise_sample> runs;
        for (double a : {0.1, 0.5, 1.0, 2.0, 3.0, 4.0})
            for (double f : {1.0, 2.5, 5.0, 8.0, 10.0, 12.0, 15.0, 20.0}) {
                const double aw = a * 2 * std::numbers::pi * f;
                // Rise rate falling linearly through zero at the truth, plus noise well below the slope.
                runs.push_back({aw, -1e-4 * (aw - truth) + 2e-4 * (u(rng) - 0.5)});
            }
        const auto e = estimate_critical_acceleration(runs);
        CHECK(std::abs(e.value - truth) <= e.uncertainty + 1e-9);
        CHECK(e.uncertainty < 0.25 * truth);
        CHECK(e.misclassified <= 2);
    }
    // Perfectly separated data: zero errors and the interpolated zero crossing.
    const auto e = estimate_critical_acceleration({{50, 0.01}, {100, 0.002}, {140, -0.002}, {400, -0.02}});
    CHECK(e.misclassified == 0);
    CHECK(e.value == doctest::Approx(120.0));
    CHECK(e.uncertainty == doctest::Approx(20.0));
    // With a tolerance the boundary is where the rate crosses -tolerance: a run that barely sinks
    // (-0.001) is not sinking, and the crossing of -0.005 lies a third of the way to the next run.
    const auto t = estimate_critical_acceleration({{100, 0.002}, {200, -0.001}, {500, -0.011}}, 0.005);
    CHECK(t.misclassified == 0);
    CHECK(t.value == doctest::Approx(200.0 + 300.0 * 0.004 / 0.010));
    CHECK(t.uncertainty == doctest::Approx(150.0));
    // Runs at one A omega (seeds, or A f products that coincide) are one value: no threshold splits
    // them, the interpolation uses their mean rate, and the order of the runs does not matter.
    std::vector<rise_sample> tied{{100, 0.004}, {150, 0.001}, {150, 0.003}, {150, -0.001}, {200, -0.002}};
    const auto e1 = estimate_critical_acceleration(tied);
    CHECK(e1.misclassified == 1);                                      // the sinking run at 150
    CHECK(e1.value == doctest::Approx(150.0 + 50.0 * 0.001 / 0.003));  // mean rate at 150: +0.001
    CHECK(e1.uncertainty == doctest::Approx(25.0));
    std::reverse(tied.begin(), tied.end());
    const auto e2 = estimate_critical_acceleration(tied);
    CHECK(e2.value == e1.value);
    CHECK(e2.misclassified == e1.misclassified);
    CHECK_THROWS_AS(estimate_critical_acceleration({{150, 0.01}, {150, -0.01}}), talus::invalid_parameter);
    // No boundary inside the data is an error, not a number.
    CHECK_THROWS_AS(estimate_critical_acceleration({{50, 0.01}, {100, 0.002}}), talus::invalid_parameter);
    CHECK_THROWS_AS(estimate_critical_acceleration({{50, 0.01}}), talus::invalid_parameter);
}

TEST_CASE("g_c per amplitude recovers an amplitude-dependent threshold and says where there is none") {
    // Truth: g_c(A) = 100 + 25 A m/s^2, with the rate linear in A omega through it (noise-free).
    auto truth = [](double a) { return 100.0 + 25.0 * a; };
    std::vector<sweep_sample> runs;
    for (double a : {4.0, 0.5, 2.0, 3.0})  // unsorted on purpose
        for (double f : {1.0, 2.5, 5.0, 8.0, 10.0, 12.0, 15.0, 20.0}) {
            const double aw = a * 2 * std::numbers::pi * f;
            runs.push_back({a, f, -1e-4 * (aw - truth(a))});
        }
    const auto by_a = estimate_critical_acceleration_by_amplitude(runs);
    REQUIRE(by_a.size() == 4);
    // A = 0.5 m/s reaches only 63 m/s^2 < 112.5: nothing sinks, so no estimate and a reason.
    CHECK(by_a[0].amplitude == 0.5);
    CHECK(by_a[0].runs == 8);
    CHECK_FALSE(by_a[0].estimate.has_value());
    CHECK(by_a[0].note.find("no sinking/non-sinking boundary") != std::string::npos);
    for (std::size_t k = 1; k < by_a.size(); ++k) {
        const auto& t = by_a[k];
        REQUIRE(t.estimate.has_value());
        CHECK(t.estimate->misclassified == 0);
        // Linear data: the interpolated zero crossing is exact.
        CHECK(t.estimate->value == doctest::Approx(truth(t.amplitude)).epsilon(1e-9));
        CHECK(t.estimate->uncertainty > 0.0);
    }
    CHECK(by_a[1].amplitude == 2.0);
    CHECK(by_a[3].amplitude == 4.0);
    // Pooled over all amplitudes the same data cannot be separated by one threshold.
    std::vector<rise_sample> pooled;
    for (const auto& r : runs) pooled.push_back({r.acceleration(), r.rise_rate});
    CHECK(estimate_critical_acceleration(pooled).misclassified > 0);
    CHECK_THROWS_AS(estimate_critical_acceleration_by_amplitude({{std::nan(""), 5.0, 0.0}}), talus::invalid_parameter);
}

TEST_CASE("rise frequency per amplitude recovers an amplitude-dependent bound, with a tolerance for runs that stay") {
    // Truth: no rise above f_r(A) = 6 + 2 A Hz; the rate falls linearly in f through it.
    auto truth = [](double a) { return 6.0 + 2.0 * a; };
    std::vector<sweep_sample> runs;
    for (double a : {1.0, 2.0, 4.0})
        for (double f : {1.0, 2.5, 5.0, 8.0, 10.0, 12.0, 15.0, 20.0}) runs.push_back({a, f, 0.002 * (truth(a) - f)});
    runs.push_back({0.5, 5.0, -0.001});  // one amplitude that never rises: no estimate
    runs.push_back({0.5, 10.0, -0.002});
    const auto by_a = estimate_rise_frequency_by_amplitude(runs);
    REQUIRE(by_a.size() == 4);
    CHECK_FALSE(by_a[0].estimate.has_value());
    CHECK(by_a[0].note.find("no rising/non-rising boundary inside the sampled range of f") != std::string::npos);
    for (std::size_t k = 1; k < by_a.size(); ++k) {
        REQUIRE(by_a[k].estimate.has_value());
        CHECK(by_a[k].estimate->misclassified == 0);
        CHECK(by_a[k].estimate->value == doctest::Approx(truth(by_a[k].amplitude)).epsilon(1e-12));
    }
    CHECK(by_a[3].estimate->uncertainty == doctest::Approx(1.5));  // between 12 and 15 Hz

    // The full-scale A = 1 m/s pattern: rises at 2.5 Hz, stays at 10 (-0.2 cm/s) and 20 Hz (+0.007 cm/s).
    const std::vector<sweep_sample> a1{{1, 2.5, 0.0398}, {1, 10, -0.0021}, {1, 20, 0.00007}};
    // By sign alone the +0.007 cm/s at 20 Hz rises: "rises at every f but 10 Hz" separates as well
    // as a bound between 2.5 and 10 Hz (one run wrong either way), so there is no estimate.
    const auto signed_only = estimate_rise_frequency_by_amplitude(a1, 0.0);
    CHECK_FALSE(signed_only[0].estimate.has_value());
    const auto tolerant = estimate_rise_frequency_by_amplitude(a1, 0.005);
    REQUIRE(tolerant[0].estimate.has_value());
    CHECK(tolerant[0].estimate->misclassified == 0);
    // Interpolated where the rate crosses +0.005 m/s between 2.5 and 10 Hz.
    CHECK(tolerant[0].estimate->value == doctest::Approx(2.5 + 7.5 * (0.0398 - 0.005) / (0.0398 + 0.0021)));
    CHECK(tolerant[0].estimate->uncertainty == doctest::Approx(3.75));
}
