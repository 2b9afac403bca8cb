// The program every consumer project builds against talus::intruder: the paper's system built from
// its constants, checked against the closed forms, so a consumer test fails if the module is found
// but does not work.
#include <talus/intruder.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

int main() {
    namespace intruder = talus::intruder;
    const intruder::constants paper;
    auto sim = intruder::make_simulation<intruder::paper_simulation>(paper, 0.2);
    // The intruder is a sphere of hollow glass, D = 6 cm: m = 4/3 pi (D/2)^3 rho.
    const double mass = 4.0 / 3.0 * std::numbers::pi * std::pow(0.03, 3) * 1000.0;
    // The cavity model's minimal amplitude sqrt(g D / 2) (seed paper, section IV).
    intruder::cavity_parameters cavity;
    cavity.gravity = paper.gravity;
    cavity.intruder_diameter = paper.intruder_diameter;
    const double a_min = intruder::minimal_amplitude(cavity);
    std::printf("intruder_mass=%.6g minimal_amplitude=%.6g gravity=%.6g\n", paper.intruder_mass(), a_min,
                -sim.gravity().y());
    const bool ok = std::abs(paper.intruder_mass() - mass) < 1e-12 &&
                    std::abs(a_min - std::sqrt(9.81 * 0.03)) < 1e-12 && sim.gravity().y() == -9.81;
    if (!ok) std::printf("FAILED: the paper's constants do not give the intruder's mass, A_min or gravity\n");
    return ok ? 0 : 1;
}
