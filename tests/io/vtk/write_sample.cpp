// Writes VTK frames with known values for read_with_vtk.py: particle i sits at (0.01 i, 0.02 i),
// radius 0.001 (1 + i % 3), velocity (0.1 i, -0.2), spin 0.5 i, force (i, 2 i), material i % 2.
#include <talus/talus.hpp>  // the umbrella, so that this also builds against single_include/

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: io_vtk_sample OUTPUT_DIRECTORY\n");
        return 2;
    }
    try {
        talus::particle_set<talus::space2> p;
        for (int i = 0; i < 25; ++i) {
            const auto k =
                p.add(Eigen::Vector2d(0.01 * i, 0.02 * i), 0.001 * (1 + i % 3), 2500.0,
                      static_cast<std::uint16_t>(i % 2), talus::body_model{}, Eigen::Vector2d(0.1 * i, -0.2));
            p.angular_velocity[k] = 0.5 * i;
            p.force[k] = Eigen::Vector2d(i, 2.0 * i);
        }
        talus::io::vtk_series ascii(argv[1], "ascii");
        ascii.write_frame(p, 0.0);
        ascii.write_frame(p, 0.5);
        talus::io::vtk_series binary(argv[1], "binary", {.binary = true});
        binary.write_frame(p, 0.5);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "io_vtk_sample: %s\n", e.what());
        return 1;
    }
    return 0;
}
