// Writes a one-marker trial with the installed library, reads it back and checks the value.
#include <gaitcmp/c3d.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc < 2) return 1;
    gaitcmp::Trial t;
    t.point_rate_hz = 100;
    t.frame_count = 2;
    t.point_labels = {"LKNE"};
    t.allocate_points();
    t.set_point(0, 1, 42.5f, 0.0f, 0.0f);
    gaitcmp::write_c3d(t, argv[1]);
    const auto r = gaitcmp::read_c3d(argv[1]);
    const bool ok = r.frame_count == 2 && !r.marker("LKNE").is_valid(0) && r.marker("LKNE").xyz(0, 1) == 42.5f;
    std::puts(ok ? "consumer: ok" : "consumer: FAILED");
    return ok ? 0 : 1;
}
