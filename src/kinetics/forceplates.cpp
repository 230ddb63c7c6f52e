// Ground reaction wrench of each force plate (docs/forceplates.md).
//
// Per plate: the channels (real units from ANALOG:SCALE/OFFSET, times CAL_MATRIX for type 4, minus
// their FORCE_PLATFORM:ZERO baseline; the two commute) give the force and the moment about the
// sensor origin in the plate frame, by the C3D guide's definition of each type; the moment is moved to the centre of the
// working surface (ORIGIN); the centre of pressure is where the wrench's central axis meets the surface
// (Shimba T., J Biomech 17(1):53-60, 1984, as BTK's GroundReactionWrenchFilter); everything is then
// turned into the lab frame with the axes given by CORNERS.
#include "gaitcmp/forceplates.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "plate_description.hpp"

namespace gaitcmp {

namespace {

using kinetics::PlateDescription;
using kinetics::ZeroRange;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A plate whose normal force is below -kReversedLoadN (and more negative than it is ever positive)
// reports the force on the plate rather than on the subject: the ground cannot pull a foot down by
// more than noise. 50 N is a tenth of a light adult's weight, far above plate noise (~1 N).
constexpr double kReversedLoadN = 50.0;

// The plate's channels as a channels x samples matrix.
Eigen::MatrixXd channel_data(const Trial& trial, const PlateDescription& d) {
    const auto samples = static_cast<Eigen::Index>(trial.analog_sample_count());
    Eigen::MatrixXd c(static_cast<Eigen::Index>(d.channels.size()), samples);
    for (std::size_t k = 0; k < d.channels.size(); ++k) {
        const auto ch = trial.analog_channel(d.channels[k]);
        for (Eigen::Index s = 0; s < samples; ++s) c(static_cast<Eigen::Index>(k), s) = ch[static_cast<std::size_t>(s)];
    }
    return c;
}

// Below this, a vertical force is no one's weight: 10 kg, lighter than anyone who walks in a gait lab.
constexpr double kLightestWalkerN = 98.0;
// How much less load than in the ZERO frames an empty plate may read (noise and drift; plate noise
// is ~1 N).
constexpr double kEmptyLevelN = 10.0;

// Whether the ZERO frames' vertical reading `fz` is the plate's empty level: no sample of the trial
// reads less load than it by more than kEmptyLevelN. The load's direction is that of the sample
// farthest from `fz` (the largest load); an offset may have either sign.
bool is_empty_level(const Eigen::MatrixXd& c, int type, double fz) {
    auto vertical = [&](Eigen::Index col) { return type == 3 ? c.col(col).segment(4, 4).sum() : c(2, col); };
    double farthest = 0.0;
    for (Eigen::Index col = 0; col < c.cols(); ++col)
        if (std::abs(vertical(col) - fz) > std::abs(farthest)) farthest = vertical(col) - fz;
    const double load_sign = farthest < 0 ? -1.0 : 1.0;
    for (Eigen::Index col = 0; col < c.cols(); ++col)
        if (load_sign * (vertical(col) - fz) < -kEmptyLevelN) return false;
    return true;
}

// Subtracts each (calibrated) channel's mean over the ZERO frames. The frames must be unloaded. A
// baseline whose vertical force is below kReversedLoadN is; one up to kLightestWalkerN is too when it
// is the plate's empty level (is_empty_level: that is its offset; sample18's plates read 57 and 68 N
// whenever no one is on them). Otherwise someone stood on the plate in those frames: no baseline is
// subtracted, with a warning.
void subtract_baseline(Eigen::MatrixXd& c, const std::optional<ZeroRange>& zero, ForcePlate& plate,
                       std::vector<std::string>& warnings) {
    if (!zero || zero->end_sample <= zero->first_sample || zero->end_sample > static_cast<std::size_t>(c.cols())) return;
    const auto first = static_cast<Eigen::Index>(zero->first_sample);
    const auto n = static_cast<Eigen::Index>(zero->end_sample - zero->first_sample);
    const Eigen::VectorXd baseline = c.middleCols(first, n).rowwise().mean();
    if (!baseline.allFinite()) return;
    const double fz = plate.type == 3 ? baseline.segment(4, 4).sum() : baseline(2);
    if (std::abs(fz) > kReversedLoadN) {
        if (std::abs(fz) >= kLightestWalkerN || !is_empty_level(c, plate.type, fz)) {
            warnings.push_back(fmt::format("force plate {}: the FORCE_PLATFORM:ZERO frames carry a load ({:.0f} N vertical); "
                                           "no baseline is subtracted",
                                           plate.number, std::abs(fz)));
            return;
        }
        warnings.push_back(fmt::format("force plate {}: the FORCE_PLATFORM:ZERO frames read {:.0f} N vertical, as the plate "
                                       "does whenever it is empty: an offset, subtracted",
                                       plate.number, std::abs(fz)));
    }
    c.colwise() -= baseline;
    plate.baseline_subtracted = true;
}

// Millimetres per length unit of a moment's unit text ("Nmm", "N.m", "ntmm", "N-M", "newton meters"),
// nullopt when the text names no newton x length unit.
std::optional<double> mm_per_moment_length_unit(std::string_view unit) {
    std::string u;
    for (char c : unit)
        if (std::isalnum(static_cast<unsigned char>(c))) u += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (std::string_view newton : {"newtons", "newton", "nt", "n"})
        if (u.starts_with(newton) && u.size() > newton.size()) return mm_per_length_unit(std::string_view(u).substr(newton.size()));
    return std::nullopt;
}

struct UnitRow {
    Eigen::Index row;  // in the type's channel order
    bool moment;       // N x length, else a length
};

// Rows of each type that carry a length: the moments of types 2 and 4 and type 1's COP and Tz. Type
// 3's channels are all forces; its lengths are ORIGIN's, in POINT units.
std::vector<UnitRow> length_rows(int type) {
    if (type == 1) return {{3, false}, {4, false}, {5, true}};
    if (type == 2 || type == 4) return {{3, true}, {4, true}, {5, true}};
    return {};
}

// Brings the plate's moment (and type 1's COP) channels into the point unit: CORNERS and ORIGIN are
// in POINT:UNITS, a moment channel's unit is its ANALOG:UNITS (a file in metres may keep its moments
// in N.mm). A unit text that names no length is taken to be the points' (as BTK takes every one).
void convert_to_point_units(const Trial& trial, const PlateDescription& d, Eigen::MatrixXd& c, std::vector<std::string>& warnings) {
    auto name = [](double mm) { return mm == 1000.0 ? "m" : mm == 10.0 ? "cm" : "mm"; };
    const double point_mm = trial.mm_per_point_unit();
    if (c.cols() == 0) return;  // Eigen would offset an empty matrix's null data (UB)
    std::optional<double> length_from, moment_from;  // the units converted from (type 1's COP; the moments)
    for (const auto [row, moment] : length_rows(d.type)) {
        const std::size_t channel = d.channels[static_cast<std::size_t>(row)];
        if (channel >= trial.analog_units.size()) continue;
        const std::string& unit = trial.analog_units[channel];
        const std::optional<double> mm = moment ? mm_per_moment_length_unit(unit) : mm_per_length_unit(unit);
        if (!mm || *mm == point_mm) continue;
        c.row(row) *= *mm / point_mm;
        (moment ? moment_from : length_from) = mm;
    }
    std::vector<std::string> what, to;
    if (length_from) {
        what.push_back(fmt::format("COP channels are in {}", name(*length_from)));
        to.push_back(name(point_mm));
    }
    if (moment_from) {
        what.push_back(fmt::format("{} in N.{}", d.type == 1 ? "free moment channel is" : "moment channels are", name(*moment_from)));
        to.push_back(fmt::format("N.{}", name(point_mm)));
    }
    if (what.empty()) return;
    warnings.push_back(fmt::format("force plate {}: its {} (ANALOG:UNITS), its corners in {} (POINT:UNITS): converted to {}", d.number,
                                   fmt::join(what, " and its "), name(point_mm), fmt::join(to, " and ")));
}

// Force and moment about the working-surface centre, plate frame; COP and free moment filled later.
struct PlateWrench {
    Eigen::Matrix3Xd force, moment, cop, free_moment;
};

// The vector from the sensor origin to the surface centre. The guide puts the origin below the
// surface with z pointing down, so ORIGIN's z is negative; files that store it positive (Vicon Nexus
// among them) have the whole vector reversed, and it is reversed back (as BTK and Visual3D do).
Eigen::Vector3d surface_offset(Eigen::Vector3d o) { return o.z() > 0 ? Eigen::Vector3d(-o) : o; }

// Types 2 and 4 (AMTI, Bertec: Fx Fy Fz Mx My Mz about the sensor origin).
void six_component(const Eigen::MatrixXd& c, const Eigen::Vector3d& origin, PlateWrench& w) {
    const Eigen::Vector3d o = surface_offset(origin);
    w.force = c.topRows(3);
    // Rows 3-5 of a trial without samples: Eigen would offset the empty matrix's null data (UB).
    if (c.cols() == 0) {
        w.moment.resize(3, 0);
        return;
    }
    w.moment = c.middleRows(3, 3);
    // M_surface = M_origin + F x (surface - origin)
    for (Eigen::Index s = 0; s < c.cols(); ++s) w.moment.col(s) += w.force.col(s).cross(o);
}

// Type 3 (Kistler: fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4; ORIGIN = a, b, az0 with a and b the sensor
// offsets from the centre). C3D guide, TYPE-3; the same equations as Kistler's manual and Visual3D.
void kistler(const Eigen::MatrixXd& c, const Eigen::Vector3d& origin, PlateWrench& w) {
    const double a = origin.x(), b = origin.y();
    const Eigen::Vector3d o = surface_offset(Eigen::Vector3d(0, 0, origin.z()));
    const Eigen::Index n = c.cols();
    w.force.resize(3, n);
    w.moment.resize(3, n);
    for (Eigen::Index s = 0; s < n; ++s) {
        const auto v = c.col(s);
        w.force.col(s) << v(0) + v(1), v(2) + v(3), v(4) + v(5) + v(6) + v(7);
        w.moment.col(s) << b * (v(4) + v(5) - v(6) - v(7)), a * (v(5) + v(6) - v(4) - v(7)),
            b * (v(1) - v(0)) + a * (v(2) - v(3));
        w.moment.col(s) += w.force.col(s).cross(o);
    }
}

// Type 1: Fx Fy Fz, the COP (x, y, on the surface, from its centre) and the free moment Tz.
void type1(const Eigen::MatrixXd& c, PlateWrench& w) {
    const Eigen::Index n = c.cols();
    w.force = c.topRows(3);
    w.moment.resize(3, n);
    w.cop.resize(3, n);
    w.free_moment.resize(3, n);
    for (Eigen::Index s = 0; s < n; ++s) {
        w.cop.col(s) << c(3, s), c(4, s), 0.0;
        w.free_moment.col(s) << 0.0, 0.0, c(5, s);
        w.moment.col(s) = w.free_moment.col(s) + w.cop.col(s).cross(w.force.col(s));  // M_S = M_P + P x F
    }
}

// The point where the central axis of the wrench meets the surface z = 0: the axis passes through
// P0 = F x M / |F|^2 along F, so P = P0 - (P0z / Fz) F; the moment there, M + F x P, is parallel to F.
void central_axis(PlateWrench& w, double min_force_n) {
    const Eigen::Index n = w.force.cols();
    w.cop.resize(3, n);
    w.free_moment.resize(3, n);
    for (Eigen::Index s = 0; s < n; ++s) {
        const Eigen::Vector3d f = w.force.col(s), m = w.moment.col(s);
        if (!(std::abs(f.z()) >= min_force_n) || !m.allFinite()) {
            w.cop.col(s).setConstant(kNaN);
            w.free_moment.col(s).setConstant(kNaN);
            continue;
        }
        const Eigen::Vector3d p0 = f.cross(m) / f.squaredNorm();
        const Eigen::Vector3d p = p0 - (p0.z() / f.z()) * f;
        w.cop.col(s) = p;
        w.free_moment.col(s) = m + f.cross(p);
    }
}

// The plate's axes in the lab from its corners: x from corner 2 to corner 1, y from corner 4 to corner
// 1 (made orthogonal to x), z = x cross y, pointing into the plate (C3D guide, CORNERS).
Eigen::Matrix3d plate_axes(const std::array<Eigen::Vector3d, 4>& c) {
    const Eigen::Vector3d x = (c[0] - c[1]).normalized();
    const Eigen::Vector3d y = ((c[0] - c[3]) - x.dot(c[0] - c[3]) * x).normalized();
    Eigen::Matrix3d r;
    r << x, y, x.cross(y);
    return r;
}

// ANALOG:SCALE of the plate's channels divided by the matrix diagonal, when it is one constant for
// the forces and one for the moments: the file's channels were already multiplied by the diagonal
// (shd01: SCALE = 0.0305 x CAL(k,k) for every channel, N.mm for N.m), and the guide says to reset
// such scales before applying the matrix. Returns the moment/force ratio of the two constants
// (1000 when the file's moments are N.mm and the matrix's N.m), or nullopt when the channels are
// unscaled (the usual case: one SCALE for all six channels).
std::optional<double> prescaled_moment_ratio(const Trial& trial, const PlateDescription& d) {
    if (d.channels.size() != 6 || !d.cal_matrix) return std::nullopt;
    const std::vector<double> scale = trial.parameters.numbers_continued("ANALOG", "SCALE");
    std::array<double, 6> r{};
    for (std::size_t k = 0; k < 6; ++k) {
        const double diag = (*d.cal_matrix)(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
        if (d.channels[k] >= scale.size() || diag == 0 || !std::isfinite(scale[d.channels[k]])) return std::nullopt;
        r[k] = scale[d.channels[k]] / diag;
    }
    auto same = [&](std::size_t a, std::size_t b) { return std::abs(r[a] - r[b]) <= 0.01 * std::abs(r[a]) && r[a] != 0; };
    bool equal_scales = true;
    for (std::size_t k = 1; k < 6; ++k) equal_scales = equal_scales && scale[d.channels[k]] == scale[d.channels[0]];
    if (equal_scales || !same(0, 1) || !same(0, 2) || !same(3, 4) || !same(3, 5)) return std::nullopt;
    return r[3] / r[0];
}

void apply_cal_matrix(const Trial& trial, const PlateDescription& d, Eigen::MatrixXd& c, ForcePlate& plate,
                      std::vector<std::string>& warnings) {
    // Type 4 is defined by its 6 x 6 matrix; an 8 x 8 one on a type 3 plate is the same correction
    // (Visual3D's type 7). Type 2 data are scaled by ANALOG:SCALE alone (C3D guide, CAL_MATRIX).
    if (d.type != 4 && !(d.type == 3 && d.cal_matrix)) return;
    if (!d.cal_matrix) {
        warnings.push_back(fmt::format("force plate {} (type 4) has no 6 x 6 FORCE_PLATFORM:CAL_MATRIX; its channels are used as stored",
                                       d.number));
        return;
    }
    Eigen::MatrixXd cal = *d.cal_matrix;
    if (const auto u = prescaled_moment_ratio(trial, d)) {
        // corrected = U CAL diag(CAL)^-1 U^-1 stored, U = diag(1, 1, 1, u, u, u): the matrix's
        // off-diagonal terms on channels already scaled by its diagonal, moments in the file's unit.
        Eigen::VectorXd unit = Eigen::VectorXd::Ones(6);
        unit.tail(3).setConstant(*u);
        const Eigen::VectorXd diag = cal.diagonal();
        cal = unit.asDiagonal() * cal * diag.cwiseInverse().asDiagonal() * unit.cwiseInverse().asDiagonal();
        warnings.push_back(fmt::format("force plate {}: ANALOG:SCALE already holds the CAL_MATRIX diagonal (scale / diagonal is one "
                                       "constant per group); only the matrix's cross-talk terms are applied",
                                       d.number));
    }
    c = cal * c;
    plate.cal_matrix_applied = true;
}

// The plate's wrench in the lab frame: F = R f, M = R m, COP = R p + centre.
void to_lab(const PlateWrench& w, ForcePlate& plate) {
    const Eigen::Matrix3d& r = plate.rotation;
    plate.force = r * w.force;
    plate.moment = r * w.moment;
    plate.cop = (r * w.cop).colwise() + plate.centre;
    plate.free_moment = r * w.free_moment;
}

// A loading must last this long to give the plate's sign: no foot loads a plate for less (a running
// foot's contact lasts 0.15 s and more), while a glitch of the ADC or a knock lasts a few samples.
constexpr double kLoadingMinS = 0.05;

// A plate reporting the force on itself is turned into the reaction on the subject (the COP does
// not change). The sign is read from the first loading (the first stretch of at least kLoadingMinS
// beyond kReversedLoadN; the longest stretch when none lasts that long): a later stretch can be a
// saturated channel (sample21's data do not match its parameters and end pinned at the ADC limit),
// and a shorter one is no foot (a one-sample glitch before the walk used to reverse the plate).
void ensure_reaction(ForcePlate& plate, double analog_rate_hz, std::vector<std::string>& warnings) {
    const auto min_samples = static_cast<std::size_t>(std::max(1.0, std::ceil(kLoadingMinS * analog_rate_hz)));
    double sum = 0.0, longest_sum = 0.0;
    std::size_t length = 0, longest = 0;
    for (std::size_t s = 0; s <= plate.sample_count(); ++s) {
        const double fz = s < plate.sample_count() ? plate.normal_force(s) : 0.0;
        if (std::abs(fz) > kReversedLoadN) {
            sum += fz;
            ++length;
            continue;
        }
        if (length > longest) longest = length, longest_sum = sum;
        if (length >= min_samples) break;
        sum = 0.0;
        length = 0;
    }
    if (!(longest_sum < 0.0)) return;
    plate.force = -plate.force;
    plate.moment = -plate.moment;
    plate.free_moment = -plate.free_moment;
    plate.reversed = true;
    warnings.push_back(fmt::format("force plate {}: its channels give the force on the plate (vertical force negative under load); "
                                   "reversed to the ground reaction on the subject",
                                   plate.number));
}

// The subject stands on a plate's working surface, so its markers lie on the side its upward normal
// (-z, the guide's z pointing into the plate) points to. Corners stored the other way round (1, 4,
// 3, 2) turn z out of the floor: the axes are then mirrored and the ground reaction points down. The
// guide fixes the order, so the plate is kept as stored, with a warning. The side is the median of
// the markers' heights above the surface over up to 200 frames; no warning without markers.
void warn_if_upside_down(const Trial& trial, const ForcePlate& plate, std::vector<std::string>& warnings) {
    std::vector<double> heights;
    const std::size_t step = std::max<std::size_t>(1, trial.frame_count / 200);
    const Eigen::Vector3d up = plate.up();
    for (std::size_t m = 0; m < trial.point_count(); ++m) {
        const MarkerView v = trial.marker(m);
        for (std::size_t f = 0; f < trial.frame_count; f += step)
            if (v.is_valid(f)) heights.push_back((v.xyz.col(static_cast<Eigen::Index>(f)).cast<double>() - plate.centre).dot(up));
    }
    if (heights.empty()) return;
    auto mid = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2);
    std::nth_element(heights.begin(), mid, heights.end());
    if (*mid < 0.0)
        warnings.push_back(fmt::format("force plate {}: the markers are below its working surface as FORCE_PLATFORM:CORNERS "
                                       "place it (corners stored the other way round?): its axes are mirrored and its vertical "
                                       "force points down",
                                       plate.number));
}

// The centre of pressure of a loaded plate lies on its working surface: a foot can press the plate
// only where the plate is. One that lies off the surface for most of the loading (its median
// distance beyond the edges more than a tenth of the shorter side, for marker-free slack at the
// edges) has wrong units or geometry, which are told, not guessed. Loaded: the normal force at least
// max(20 N, 5 % of its peak), where the BTK check compares COPs, for kLoadingMinS at least.
void warn_if_cop_off_plate(const ForcePlate& plate, double analog_rate_hz, double point_mm, std::vector<std::string>& warnings) {
    double peak = 0.0;
    for (std::size_t s = 0; s < plate.sample_count(); ++s) peak = std::max(peak, plate.normal_force(s));
    const double loaded = std::max(20.0, 0.05 * peak);
    const double hx = (plate.corners[0] - plate.corners[1]).norm() / 2, hy = (plate.corners[0] - plate.corners[3]).norm() / 2;
    std::vector<double> beyond;
    for (std::size_t s = 0; s < plate.sample_count(); ++s) {
        const Eigen::Vector3d p = plate.cop.col(static_cast<Eigen::Index>(s));
        if (!(plate.normal_force(s) >= loaded) || !p.allFinite()) continue;
        const Eigen::Vector3d local = plate.rotation.transpose() * (p - plate.centre);
        beyond.push_back(std::max({std::abs(local.x()) - hx, std::abs(local.y()) - hy, 0.0}));
    }
    if (beyond.empty() || static_cast<double>(beyond.size()) < kLoadingMinS * analog_rate_hz) return;
    auto mid = beyond.begin() + static_cast<std::ptrdiff_t>(beyond.size() / 2);
    std::nth_element(beyond.begin(), mid, beyond.end());
    if (!(*mid > 0.1 * 2 * std::min(hx, hy))) return;
    warnings.push_back(fmt::format("force plate {}: under load its centre of pressure lies off the plate ({:.0f} mm beyond its edges, "
                                   "median): check the moment channels' ANALOG:UNITS against POINT:UNITS, and FORCE_PLATFORM:ORIGIN",
                                   plate.number, *mid * point_mm));
}

ForcePlate compute_plate(const Trial& trial, const PlateDescription& d, const std::optional<ZeroRange>& zero,
                         const ForcePlateOptions& options, std::vector<std::string>& warnings) {
    ForcePlate plate;
    plate.number = d.number;
    plate.type = d.type;
    plate.channels = d.channels;
    plate.corners = d.corners;
    plate.rotation = plate_axes(d.corners);
    plate.centre = (d.corners[0] + d.corners[1] + d.corners[2] + d.corners[3]) / 4.0;
    Eigen::MatrixXd c = channel_data(trial, d);
    apply_cal_matrix(trial, d, c, plate, warnings);
    if (options.subtract_zero_baseline) subtract_baseline(c, zero, plate, warnings);
    convert_to_point_units(trial, d, c, warnings);
    PlateWrench w;
    if (d.type == 1) {
        plate.origin = d.origin;
        type1(c, w);
        for (Eigen::Index s = 0; s < c.cols(); ++s)
            if (!(std::abs(w.force(2, s)) >= options.cop_min_force_n)) {
                w.cop.col(s).setConstant(kNaN);
                w.free_moment.col(s).setConstant(kNaN);
            }
    } else {
        plate.origin = d.type == 3 ? surface_offset(Eigen::Vector3d(0, 0, d.origin.z())) : surface_offset(d.origin);
        if (d.type == 3) {
            kistler(c, d.origin, w);
        } else {
            six_component(c, d.origin, w);
        }
        central_axis(w, options.cop_min_force_n);
    }
    to_lab(w, plate);
    ensure_reaction(plate, trial.analog_rate_hz, warnings);
    warn_if_upside_down(trial, plate, warnings);
    warn_if_cop_off_plate(plate, trial.analog_rate_hz, trial.mm_per_point_unit(), warnings);
    return plate;
}

}  // namespace

ForcePlates force_plates(const Trial& trial, const ForcePlateOptions& options) {
    ForcePlates out;
    out.analog_rate_hz = trial.analog_rate_hz;
    out.length_unit = trial.point_units;
    const std::vector<PlateDescription> descriptions = kinetics::read_plate_descriptions(trial, out.warnings);
    if (descriptions.empty()) return out;
    const std::optional<ZeroRange> zero = kinetics::zero_range(trial, out.warnings);
    for (const auto& d : descriptions) out.plates.push_back(compute_plate(trial, d, zero, options, out.warnings));
    return out;
}

std::vector<std::array<Eigen::Vector3d, 4>> force_plate_corners(const Trial& trial) {
    std::vector<std::string> warnings;  // force_plates reports them
    std::vector<std::array<Eigen::Vector3d, 4>> out;
    for (const auto& d : kinetics::read_plate_descriptions(trial, warnings)) out.push_back(d.corners);
    return out;
}

}  // namespace gaitcmp
