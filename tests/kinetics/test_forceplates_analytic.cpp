// Force plates on hand-built trials: a known load on a known plate of each type, written into the
// channels by the physics of the plate (C3D guide, types 1-4), must come back as that load: force,
// centre of pressure and free moment in the lab. And bad descriptions: warnings, never a crash.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "gaitcmp/forceplates.hpp"
#include "test_support.hpp"

namespace gaitcmp {
namespace {

// The plate: its axes in the lab are x = -X, y = +Y, z = -Z (pointing into the plate, as Vicon's
// plates), the surface centre at (300, 200, 0), 500 x 400 mm.
const Eigen::Vector3d kCentre(300, 200, 0);
Eigen::Matrix3d plate_rotation() {
    Eigen::Matrix3d r;
    r << -1, 0, 0, 0, 1, 0, 0, 0, -1;
    return r;
}

std::vector<float> corners() {
    const Eigen::Matrix3d r = plate_rotation();
    std::vector<float> out;
    for (const auto& c : {Eigen::Vector3d(250, 200, 0), Eigen::Vector3d(-250, 200, 0), Eigen::Vector3d(-250, -200, 0),
                          Eigen::Vector3d(250, -200, 0)}) {
        const Eigen::Vector3d lab = kCentre + r * c;
        for (int a = 0; a < 3; ++a) out.push_back(static_cast<float>(lab(a)));
    }
    return out;
}

Parameter with_dims(Parameter p, std::vector<int> dims) {
    p.dims = std::move(dims);
    return p;
}

// A one-plate trial whose channels hold `values` (one column per analog sample, in the type's order).
Trial plate_trial(int type, const Eigen::MatrixXd& values, const Eigen::Vector3d& origin,
                  const std::optional<Eigen::MatrixXd>& cal = std::nullopt) {
    Trial t;
    t.source = "hand-built";
    t.point_rate_hz = 100;
    t.analog_rate_hz = 200;
    t.analog_samples_per_frame = 2;
    t.frame_count = static_cast<std::size_t>(values.cols()) / 2;
    t.point_units = "mm";
    const auto n = static_cast<std::size_t>(values.rows());
    for (std::size_t c = 0; c < n; ++c) {
        t.analog_labels.push_back("CH" + std::to_string(c + 1));
        t.analog_units.push_back("");
        t.analog_descriptions.push_back("");
    }
    t.analog.resize(n * t.analog_sample_count());
    for (std::size_t c = 0; c < n; ++c)
        for (std::size_t s = 0; s < t.analog_sample_count(); ++s)
            t.analog[c * t.analog_sample_count() + s] = static_cast<float>(values(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(s)));
    std::vector<std::int32_t> channels;
    for (std::size_t c = 0; c < n; ++c) channels.push_back(static_cast<std::int32_t>(c + 1));
    t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("USED", {1}));
    t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("TYPE", {type}));
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_ints("CHANNEL", channels), {static_cast<int>(n), 1}));
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CORNERS", corners()), {3, 4, 1}));
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("ORIGIN", {static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                                                                      static_cast<float>(origin.z())}),
                                                 {3, 1}));
    if (cal) {
        std::vector<float> v;
        for (Eigen::Index col = 0; col < cal->cols(); ++col)
            for (Eigen::Index row = 0; row < cal->rows(); ++row) v.push_back(static_cast<float>((*cal)(row, col)));
        t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CAL_MATRIX", v), {static_cast<int>(cal->rows()),
                                                                                               static_cast<int>(cal->cols()), 1}));
    }
    return t;
}

// The load: reaction on the subject F (lab), applied at the surface point P (lab), plus a torque T
// about the vertical (lab), in plate coordinates.
struct Load {
    Eigen::Vector3d force_lab, point_lab, torque_lab;
    Eigen::Vector3d f() const { return plate_rotation().transpose() * force_lab; }
    Eigen::Vector3d p() const { return plate_rotation().transpose() * (point_lab - kCentre); }
    Eigen::Vector3d t() const { return plate_rotation().transpose() * torque_lab; }
};

const Eigen::Vector3d kOrigin(1.5, -2.0, -40.0);  // sensor origin -> surface centre (plate frame)

// Types 2 and 4: Fx Fy Fz and the moment about the sensor origin, (ORIGIN + p) x f + t.
Eigen::VectorXd six_channels(const Load& l) {
    Eigen::VectorXd v(6);
    v << l.f(), (kOrigin + l.p()).cross(l.f()) + l.t();
    return v;
}

// Type 3: sensors at (+-a, +-b) in the sensor plane, the surface az0 above it (ORIGIN z < 0); the
// vertical sensors carry the moment about the sensor plane's centre, the horizontal ones the twist.
Eigen::VectorXd kistler_channels(const Load& l, double a, double b, double az0) {
    const Eigen::Vector3d f = l.f(), r = l.p() + Eigen::Vector3d(0, 0, az0);
    const Eigen::Vector3d m = r.cross(f) + l.t();
    Eigen::VectorXd v(8);
    const double q = f.z() / 4, mx = m.x() / (4 * b), my = m.y() / (4 * a);
    v << f.x() / 2 - m.z() / (2 * b), f.x() / 2 + m.z() / (2 * b), f.y() / 2, f.y() / 2,  //
        q + mx - my, q + mx + my, q - mx + my, q - mx - my;
    return v;
}

Eigen::MatrixXd repeat(const Eigen::VectorXd& v, int samples) { return v.replicate(1, samples); }

void expect_load(const ForcePlates& fp, const Load& l, double tol = 1e-3) {
    ASSERT_EQ(fp.plates.size(), 1u);
    const ForcePlate& p = fp.plates[0];
    ASSERT_EQ(p.sample_count(), 8u);
    for (Eigen::Index s = 0; s < 8; ++s) {
        EXPECT_LT((p.force.col(s) - l.force_lab).norm(), tol * 10) << "sample " << s;
        EXPECT_LT((p.cop.col(s) - l.point_lab).norm(), tol) << "sample " << s << ": " << p.cop.col(s).transpose();
        EXPECT_LT((p.free_moment.col(s) - l.torque_lab).norm(), tol * 100) << "sample " << s;
        // The moment about the surface centre: (P - centre) x F + T.
        const Eigen::Vector3d m = (l.point_lab - kCentre).cross(l.force_lab) + l.torque_lab;
        EXPECT_LT((p.moment.col(s) - m).norm(), tol * 100) << "sample " << s;
    }
}

const Load kSlanted{{30, -20, 700}, {350, 150, 0}, {0, 0, 0}};
const Load kTwisted{{0, 0, 650}, {180, 260, 0}, {0, 0, 2500}};

TEST(ForcePlatesAnalytic, Type2PointLoadGivesItsForceAndCop) {
    for (const Load& l : {kSlanted, kTwisted}) expect_load(force_plates(plate_trial(2, repeat(six_channels(l), 8), kOrigin)), l);
}

// A truncated file can hold the plates' description and no analog sample: every type gives a plate
// with no sample (and no undefined behaviour on the way: UBSan caught an offset into the empty
// channel matrix of types 2 and 4, found by the fuzzer).
TEST(ForcePlatesAnalytic, APlateWithoutSamplesHasEmptySeries) {
    for (const int type : {1, 2, 3, 4}) {
        SCOPED_TRACE(type);
        const Eigen::Index channels = type == 3 ? 8 : 6;
        const ForcePlates fp = force_plates(plate_trial(type, Eigen::MatrixXd(channels, 0), kOrigin,
                                                        type == 4 ? std::optional<Eigen::MatrixXd>(Eigen::MatrixXd::Identity(6, 6))
                                                                  : std::nullopt));
        ASSERT_EQ(fp.plates.size(), 1u);
        EXPECT_EQ(fp.plates[0].force.cols(), 0);
        EXPECT_EQ(fp.plates[0].moment.cols(), 0);
        EXPECT_EQ(fp.plates[0].cop.cols(), 0);
    }
}

TEST(ForcePlatesAnalytic, Type2OriginStoredPositiveIsReversed) {
    // Vicon Nexus stores ORIGIN with z > 0: the whole vector is the opposite of the guide's.
    expect_load(force_plates(plate_trial(2, repeat(six_channels(kSlanted), 8), -kOrigin)), kSlanted);
}

TEST(ForcePlatesAnalytic, Type4CrossTalkIsRemovedByTheCalibrationMatrix) {
    Eigen::MatrixXd cal(6, 6);  // c3d.org sample10's matrix (N/V, N.mm/V), full of cross-talk
    cal << 1.527, -0.005, 0, 0, 0.002, -0.002, 0.014, 1.539, -0.009, 0.002, -0.001, -0.005, 0.046, -0.019, 5.988, 0, 0, -0.002,
        -4.284, 17.16, 13.233, 741.871, -1.682, -3.25, -5.494, 5.668, 13.25, -0.539, 739.631, -0.594, 2.856, -9.639, 4.609,
        -0.597, 2.042, 391.879;
    for (const Load& l : {kSlanted, kTwisted}) {
        const Eigen::VectorXd volts = cal.partialPivLu().solve(six_channels(l));
        const ForcePlates fp = force_plates(plate_trial(4, repeat(volts, 8), kOrigin, cal));
        ASSERT_EQ(fp.plates.size(), 1u);
        EXPECT_TRUE(fp.plates[0].cal_matrix_applied);
        expect_load(fp, l, 2e-3);
    }
}

TEST(ForcePlatesAnalytic, Type3KistlerSensorsGiveTheLoad) {
    const Eigen::Vector3d origin(120, 200, -58);  // a, b, az0
    for (const Load& l : {kSlanted, kTwisted})
        expect_load(force_plates(plate_trial(3, repeat(kistler_channels(l, 120, 200, -58), 8), origin)), l);
}

TEST(ForcePlatesAnalytic, Type1StoresTheCopItself) {
    for (const Load& l : {kSlanted, kTwisted}) {
        Eigen::VectorXd v(6);
        v << l.f(), l.p().x(), l.p().y(), l.t().z();
        expect_load(force_plates(plate_trial(1, repeat(v, 8), Eigen::Vector3d::Zero())), l);
    }
}

TEST(ForcePlatesAnalytic, NoCopBelowTheThreshold) {
    const Load light{{0, 0, 5}, {350, 150, 0}, {0, 0, 0}};
    const ForcePlates fp = force_plates(plate_trial(2, repeat(six_channels(light), 8), kOrigin));
    ASSERT_EQ(fp.plates.size(), 1u);
    EXPECT_FALSE(fp.plates[0].cop.col(0).allFinite());
    EXPECT_FALSE(fp.plates[0].free_moment.col(0).allFinite());
    EXPECT_NEAR(fp.plates[0].force(2, 0), 5.0, 1e-4);
    const nlohmann::json j = force_plates_to_json(fp);
    EXPECT_TRUE(j["plates"][0]["cop"][0].is_null());
}

TEST(ForcePlatesAnalytic, ForceOnThePlateIsReversedToTheReaction) {
    Load on_plate = kSlanted;
    on_plate.force_lab = -kSlanted.force_lab;  // the file stores the subject's push on the plate
    const ForcePlates fp = force_plates(plate_trial(2, repeat(six_channels(on_plate), 8), kOrigin));
    ASSERT_EQ(fp.plates.size(), 1u);
    EXPECT_TRUE(fp.plates[0].reversed);
    expect_load(fp, kSlanted);
}

// The sign comes from the first loading long enough to be a foot (0.05 s): a one-sample glitch of
// the opposite sign before it (an ADC spike) no longer reverses the plate. 0.2 s of a push on the
// plate after one 200 N sample of reaction: reversed, as without the glitch.
TEST(ForcePlatesAnalytic, AGlitchBeforeTheLoadingDoesNotDecideThePlatesSign) {
    Load on_plate = kSlanted;
    on_plate.force_lab = -kSlanted.force_lab;  // the file stores the subject's push on the plate
    Eigen::MatrixXd values = repeat(six_channels(on_plate), 50);
    values.leftCols(10).setZero();
    Load glitch = kSlanted;
    glitch.force_lab = Eigen::Vector3d(0, 0, 200);
    values.col(2) = six_channels(glitch);
    const ForcePlates fp = force_plates(plate_trial(2, values, kOrigin));
    ASSERT_EQ(fp.plates.size(), 1u);
    EXPECT_TRUE(fp.plates[0].reversed);
    EXPECT_NEAR(fp.plates[0].force(2, 30), kSlanted.force_lab.z(), 1e-2);
}

// Corner 3 must lie where corners 1, 2 and 4 put it (a rectangle): one stored on corner 1 made the
// centre, and every COP, 125 mm off without a word. Such a plate is skipped, with a warning.
TEST(ForcePlatesAnalytic, CornersThatAreNoRectangleSkipThePlate) {
    Trial t = plate_trial(2, repeat(six_channels(kSlanted), 8), kOrigin);
    std::vector<float> c = corners();
    for (int a = 0; a < 3; ++a) c[static_cast<std::size_t>(6 + a)] = c[static_cast<std::size_t>(a)];
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CORNERS", c), {3, 4, 1}));
    const ForcePlates fp = force_plates(t);
    EXPECT_TRUE(fp.plates.empty());
    ASSERT_FALSE(fp.warnings.empty());
    EXPECT_NE(fp.warnings[0].find("FORCE_PLATFORM:CORNERS do not form a rectangle (corner 3 is 640 mm"), std::string::npos)
        << fp.warnings[0];
}

// The subject's markers lie above the working surface. With the corners stored the other way round
// (1, 4, 3, 2), the plate's upward normal points into the floor and its vertical force down: kept as
// stored (the guide fixes the order), with a warning. Markers 1 m above the floor.
TEST(ForcePlatesAnalytic, CornersStoredTheOtherWayRoundAreWarnedAbout) {
    const auto with_marker = [](Trial t) {
        t.point_labels = {"SACR"};
        t.point_descriptions = {""};
        t.allocate_points();
        for (std::size_t f = 0; f < t.frame_count; ++f) t.set_point(0, f, 300.0f, 200.0f, 1000.0f);
        return t;
    };
    const Trial good = with_marker(plate_trial(2, repeat(six_channels(kSlanted), 8), kOrigin));
    EXPECT_TRUE(force_plates(good).warnings.empty());
    Trial t = good;
    std::vector<float> c = corners(), reversed;
    for (int k : {0, 3, 2, 1})
        for (int a = 0; a < 3; ++a) reversed.push_back(c[static_cast<std::size_t>(3 * k + a)]);
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CORNERS", reversed), {3, 4, 1}));
    const ForcePlates fp = force_plates(t);
    ASSERT_EQ(fp.plates.size(), 1u);
    ASSERT_FALSE(fp.warnings.empty());
    EXPECT_NE(fp.warnings[0].find("force plate 1: the markers are below its working surface"), std::string::npos) << fp.warnings[0];
}

TEST(ForcePlatesAnalytic, ZeroBaselineIsSubtractedOnlyWhenThePlateIsEmpty) {
    Eigen::MatrixXd values = repeat(six_channels(kSlanted), 8);
    Eigen::VectorXd offset(6);
    offset << 2, -3, 15, 100, -200, 50;
    values.rightCols(4) += repeat(six_channels(kSlanted), 4);  // frames 3-4 add a second load
    values.colwise() += offset;
    values.leftCols(4).colwise() -= six_channels(kSlanted);     // frames 1-2: empty plate, offset only
    Trial t = plate_trial(2, values, kOrigin);
    t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("ZERO", {1, 2}));
    ForcePlates fp = force_plates(t);
    ASSERT_EQ(fp.plates.size(), 1u);
    EXPECT_TRUE(fp.plates[0].baseline_subtracted);
    EXPECT_NEAR(fp.plates[0].force.col(0).norm(), 0.0, 1e-3);
    EXPECT_NEAR(fp.plates[0].force(2, 7), 2 * 700.0, 1e-2);
    // ZERO over loaded frames (3-4) is not a baseline.
    t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("ZERO", {3, 4}));
    fp = force_plates(t);
    EXPECT_FALSE(fp.plates[0].baseline_subtracted);
    EXPECT_FALSE(fp.warnings.empty());
    // Vicon's 1 0 and the guide's 0 0 mean none.
    for (const auto& z : {std::vector<std::int32_t>{1, 0}, std::vector<std::int32_t>{0, 0}, std::vector<std::int32_t>{0, 2}}) {
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("ZERO", z));
        EXPECT_FALSE(force_plates(t).plates[0].baseline_subtracted);
    }
}

bool mentions(const ForcePlates& fp, const std::string& text) {
    return std::any_of(fp.warnings.begin(), fp.warnings.end(), [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

// A plate whose every unloaded sample reads the same few tens of newtons (c3d.org sample18's read 57
// and 68 N) has an offset, not a load, in its ZERO frames: it is subtracted, as the issue asks,
// when the level is below anyone's weight (98 N, 10 kg) and the plate never reads less load. The
// offset may lie either way of zero: against the load's direction, the loading ramp passes through
// 0 N (a sample here reads 0 N), which is still no less load than the empty plate.
TEST(ForcePlatesAnalytic, AZeroLevelBelowAnyonesWeightIsTheEmptyPlatesOffset) {
    const Eigen::VectorXd load = six_channels(kSlanted);
    auto with_offset = [&](double newtons, int empty_frames_without_it) {
        Eigen::MatrixXd values = repeat(load, 16);  // 8 frames of 2 samples
        values.leftCols(4).setZero();               // frames 1-2 (ZERO): empty
        values.rightCols(4).setZero();              // frames 7-8: empty too
        values.col(4) = load * (std::abs(newtons) / 700.0);  // the loading ramp passes |offset| N of load
        Eigen::VectorXd offset = Eigen::VectorXd::Zero(6);
        offset(2) = std::copysign(std::abs(newtons), newtons * load(2));  // > 0: in the direction a load reads
        values.colwise() += offset;
        values.rightCols(empty_frames_without_it).colwise() -= offset;
        Trial t = plate_trial(2, values, kOrigin);
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("ZERO", {1, 2}));
        return force_plates(t);
    };
    for (double offset : {60.0, -60.0}) {
        SCOPED_TRACE(offset);
        const ForcePlates fp = with_offset(offset, 0);
        ASSERT_EQ(fp.plates.size(), 1u);
        EXPECT_TRUE(fp.plates[0].baseline_subtracted);
        EXPECT_NEAR(fp.plates[0].force.col(0).norm(), 0.0, 1e-3);
        EXPECT_NEAR(fp.plates[0].force.col(15).norm(), 0.0, 1e-3);
        EXPECT_NEAR(fp.plates[0].force(2, 8), 700.0, 1e-2);
        EXPECT_TRUE(mentions(fp, "read 60 N vertical, as the plate does whenever it is empty: an offset, subtracted"));
    }
    // The same 60 N, but the plate reads 0 N later when empty: something lay on it in the ZERO frames.
    ForcePlates fp = with_offset(60.0, 4);
    EXPECT_FALSE(fp.plates[0].baseline_subtracted);
    EXPECT_TRUE(mentions(fp, "carry a load (60 N vertical)"));
    // 120 N could be a small child standing still through the trial: not taken for an offset.
    fp = with_offset(120.0, 0);
    EXPECT_FALSE(fp.plates[0].baseline_subtracted);
    EXPECT_TRUE(mentions(fp, "carry a load (120 N vertical)"));
}

TEST(ForcePlatesAnalytic, BadDescriptionsSkipThePlateWithAReason) {
    const Trial good = plate_trial(2, repeat(six_channels(kSlanted), 8), kOrigin);
    {
        Trial t = good;
        t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_ints("CHANNEL", {1, 2, 3, 4, 5, 9}), {6, 1}));
        const ForcePlates fp = force_plates(t);
        EXPECT_TRUE(fp.plates.empty());
        EXPECT_TRUE(mentions(fp, "analog channel 9 but the trial has 6"));
    }
    {
        Trial t = good;
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("TYPE", {6}));
        EXPECT_TRUE(mentions(force_plates(t), "type 6 is not supported"));
    }
    {
        Trial t = good;
        t.parameters.erase("FORCE_PLATFORM", "CORNERS");
        EXPECT_TRUE(mentions(force_plates(t), "CORNERS"));
    }
    {
        Trial t = good;
        t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CORNERS", std::vector<float>(12, 1.0f)), {3, 4, 1}));
        EXPECT_TRUE(mentions(force_plates(t), "do not form a plate"));
    }
    {
        Trial t = good;
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("USED", {3}));
        const ForcePlates fp = force_plates(t);
        EXPECT_EQ(fp.plates.size(), 1u);
        EXPECT_TRUE(mentions(fp, "TYPE lists 1 plates"));
    }
    {
        Trial t = good;
        t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("USED", {30000}));
        EXPECT_LE(force_plates(t).plates.size(), 1u);
    }
    {
        Trial t = good;
        t.parameters.erase("FORCE_PLATFORM", "CHANNEL");
        EXPECT_TRUE(mentions(force_plates(t), "CHANNEL is missing"));
    }
    {
        Trial t = plate_trial(4, repeat(six_channels(kSlanted), 8), kOrigin);  // type 4 without a matrix
        const ForcePlates fp = force_plates(t);
        EXPECT_EQ(fp.plates.size(), 1u);
        EXPECT_TRUE(mentions(fp, "no 6 x 6 FORCE_PLATFORM:CAL_MATRIX"));
    }
    Trial none = good;
    none.parameters.groups.clear();
    EXPECT_TRUE(force_plates(none).plates.empty());
}

// force_plate_corners: where the plates are, without their wrenches: the stored corners of the
// plates force_plates uses, none for a plate it skips.
TEST(ForcePlatesAnalytic, CornersAreThoseOfTheUsablePlates) {
    Trial t = plate_trial(2, repeat(six_channels(kSlanted), 8), kOrigin);
    const auto c = force_plate_corners(t);
    ASSERT_EQ(c.size(), 1u);
    const std::vector<float> stored = corners();
    for (std::size_t k = 0; k < 4; ++k)
        for (int a = 0; a < 3; ++a) EXPECT_EQ(c[0][k](a), stored[3 * k + static_cast<std::size_t>(a)]) << "corner " << k + 1;
    EXPECT_DOUBLE_EQ(c[0][2].x(), 550.0);  // (300, 200, 0) + (-1, 1, -1) * (-250, -200, 0)
    EXPECT_DOUBLE_EQ(c[0][2].y(), 0.0);
    t.parameters.set("FORCE_PLATFORM", Parameter::make_ints("TYPE", {6}));
    EXPECT_TRUE(force_plate_corners(t).empty());
    t.parameters.groups.clear();
    EXPECT_TRUE(force_plate_corners(t).empty());
}

// The trial in metres (POINT:UNITS, CORNERS, ORIGIN), its channels kept as they are, with the units
// `moment_unit` on the channels that carry a length (rows 3-5).
Trial in_metres(Trial t, const Eigen::Vector3d& origin_mm, const std::string& moment_unit) {
    t.point_units = "m";
    std::vector<float> c = corners();
    for (float& v : c) v /= 1000.0f;
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("CORNERS", c), {3, 4, 1}));
    const Eigen::Vector3f o = (origin_mm / 1000.0).cast<float>();
    t.parameters.set("FORCE_PLATFORM", with_dims(Parameter::make_floats("ORIGIN", {o.x(), o.y(), o.z()}), {3, 1}));
    for (std::size_t ch = 3; ch < 6; ++ch) t.analog_units[ch] = moment_unit;
    return t;
}

// The load of kSlanted and kTwisted with its lengths in metres.
Load metres(Load l) {
    l.point_lab /= 1000.0;
    l.torque_lab /= 1000.0;
    return l;
}

void expect_load_in_metres(const ForcePlates& fp, const Load& mm_load) {
    ASSERT_EQ(fp.plates.size(), 1u);
    const ForcePlate& p = fp.plates[0];
    const Load l = metres(mm_load);
    for (Eigen::Index s = 0; s < 8; ++s) {
        EXPECT_LT((p.force.col(s) - l.force_lab).norm(), 1e-2) << "sample " << s;
        EXPECT_LT((p.cop.col(s) - l.point_lab).norm(), 1e-6) << "sample " << s << ": " << p.cop.col(s).transpose();
        EXPECT_LT((p.free_moment.col(s) - l.torque_lab).norm(), 1e-4) << "sample " << s;
        const Eigen::Vector3d m = (l.point_lab - kCentre / 1000.0).cross(l.force_lab) + l.torque_lab;
        EXPECT_LT((p.moment.col(s) - m).norm(), 1e-4) << "sample " << s;
    }
}

// CORNERS and ORIGIN are in POINT:UNITS and a moment channel in its ANALOG:UNITS: a file in metres
// whose moments are N.mm (as most plates' amplifiers give them) has them converted to N.m, with a
// warning, and its COP is where the load is, in metres (it was 1000 times too far from the centre,
// 150 m off a 0.5 m plate, and no contact was found). Type 1's COP channels in mm likewise. The
// other way round too: moments stored in N.m in a file in millimetres. Without a unit on the
// channels they are taken to be in the points' unit.
TEST(ForcePlatesAnalytic, MomentChannelsInAnotherLengthUnitThanThePointsAreConverted) {
    for (const Load& l : {kSlanted, kTwisted}) {
        for (const std::string unit : {"Nmm", "N.mm", "N-mm", "ntmm", "Newton millimeters"}) {
            SCOPED_TRACE(unit);
            const ForcePlates fp = force_plates(in_metres(plate_trial(2, repeat(six_channels(l), 8), kOrigin), kOrigin, unit));
            expect_load_in_metres(fp, l);
            EXPECT_TRUE(mentions(fp, "force plate 1: its moment channels are in N.mm (ANALOG:UNITS), its corners in m (POINT:UNITS): "
                                     "converted to N.m"))
                << ::testing::PrintToString(fp.warnings);
        }
        Eigen::VectorXd v(6);
        v << l.f(), l.p().x(), l.p().y(), l.t().z();
        Trial t1 = in_metres(plate_trial(1, repeat(v, 8), Eigen::Vector3d::Zero()), Eigen::Vector3d::Zero(), "mm");
        t1.analog_units[5] = "Nmm";  // Tz
        const ForcePlates type1 = force_plates(t1);
        SCOPED_TRACE("type 1");
        expect_load_in_metres(type1, l);
        EXPECT_TRUE(mentions(type1, "force plate 1: its COP channels are in mm and its free moment channel is in N.mm (ANALOG:UNITS), "
                                    "its corners in m (POINT:UNITS): converted to m and N.m"))
            << ::testing::PrintToString(type1.warnings);
    }
    // Type 1 in millimetres with only its Tz in N.m: only the free moment is converted and named.
    {
        Eigen::VectorXd v(6);
        v << kTwisted.f(), kTwisted.p().x(), kTwisted.p().y(), kTwisted.t().z() / 1000.0;
        Trial t1 = plate_trial(1, repeat(v, 8), Eigen::Vector3d::Zero());
        t1.analog_units[3] = t1.analog_units[4] = "mm";
        t1.analog_units[5] = "N.m";
        const ForcePlates fp = force_plates(t1);
        expect_load(fp, kTwisted);
        EXPECT_TRUE(mentions(fp, "force plate 1: its free moment channel is in N.m (ANALOG:UNITS), its corners in mm (POINT:UNITS): "
                                 "converted to N.mm"))
            << ::testing::PrintToString(fp.warnings);
    }
    // Millimetre points, moments stored in N.m.
    Eigen::VectorXd nm = six_channels(kSlanted);
    nm.tail(3) /= 1000.0;
    Trial t = plate_trial(2, repeat(nm, 8), kOrigin);
    for (std::size_t ch = 3; ch < 6; ++ch) t.analog_units[ch] = "N.m";
    expect_load(force_plates(t), kSlanted);
    // The units the points have, or none: nothing converted, nothing said.
    for (const std::string unit : {"m", "N.m", "", "V", "N"}) {
        SCOPED_TRACE(unit);
        Eigen::VectorXd in_m = six_channels(kSlanted);
        in_m.tail(3) /= 1000.0;
        const ForcePlates same = force_plates(in_metres(plate_trial(2, repeat(in_m, 8), kOrigin), kOrigin, unit == "m" ? "Nm" : unit));
        expect_load_in_metres(same, kSlanted);
        EXPECT_TRUE(same.warnings.empty()) << ::testing::PrintToString(same.warnings);
    }
}

// A COP off the plate under load is no foot's: the moments' units (or ORIGIN) are wrong, and it is
// said. Here the metres file's N.mm moments carry no unit, so the COP stands ~150 m away.
TEST(ForcePlatesAnalytic, ACopOffThePlateUnderLoadIsWarnedAbout) {
    Trial t = in_metres(plate_trial(2, repeat(six_channels(kSlanted), 16), kOrigin), kOrigin, "");
    const ForcePlates fp = force_plates(t);
    EXPECT_TRUE(mentions(fp, "force plate 1: under load its centre of pressure lies off the plate (")) << ::testing::PrintToString(fp.warnings);
    EXPECT_TRUE(mentions(fp, "mm beyond its edges, median): check the moment channels' ANALOG:UNITS against POINT:UNITS"));
    // The same load with the units right: silent.
    t.analog_units[3] = t.analog_units[4] = t.analog_units[5] = "Nmm";
    EXPECT_FALSE(mentions(force_plates(t), "off the plate"));
    EXPECT_FALSE(mentions(force_plates(plate_trial(2, repeat(six_channels(kSlanted), 16), kOrigin)), "off the plate"));
}

TEST(ForcePlatesAnalytic, CsvHasOneRowPerAnalogSample) {
    const ForcePlates fp = force_plates(plate_trial(2, repeat(six_channels(kSlanted), 8), kOrigin));
    const std::string csv = force_plates_to_csv(fp);
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);
    EXPECT_EQ(csv.rfind("sample,time_s,FP1_Fx,FP1_Fy,FP1_Fz,FP1_Mx", 0), 0u);
    EXPECT_NE(csv.find("\n7,0.035,30,-20,700,"), std::string::npos) << csv.substr(0, 300);
}

// Random damage to every FORCE_PLATFORM parameter (fixed seed): a result or warnings, never an
// exception or a crash (the suite also runs under ASan + UBSan).
TEST(ForcePlatesAnalytic, DamagedParametersNeverThrow) {
    const Trial good = plate_trial(4, repeat(six_channels(kSlanted), 8), kOrigin, Eigen::MatrixXd::Identity(6, 6));
    std::mt19937 rng(12);
    const float specials[] = {0.0f, -1.0f, 1e30f, -1e30f, std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(), 7.0f, 65535.0f};
    for (int round = 0; round < 400; ++round) {
        Trial t = good;
        for (auto& p : t.parameters.group("FORCE_PLATFORM")->parameters) {
            if (rng() % 3 != 0) continue;
            if (p.type == ParameterType::Float && !p.floats.empty()) {
                p.floats[rng() % p.floats.size()] = specials[rng() % 8];
                if (rng() % 4 == 0) p.floats.resize(rng() % (p.floats.size() + 1));
            } else if (!p.ints.empty()) {
                p.ints[rng() % p.ints.size()] = static_cast<std::int32_t>(rng() % 70000) - 35000;
                if (rng() % 4 == 0) p.ints.resize(rng() % (p.ints.size() + 1));
            }
            if (rng() % 5 == 0) p.dims = {static_cast<int>(rng() % 9), static_cast<int>(rng() % 9)};
        }
        ForcePlates fp;
        EXPECT_NO_THROW(fp = force_plates(t)) << "round " << round;
        EXPECT_NO_THROW(force_plates_to_json(fp).dump());
    }
}

}  // namespace
}  // namespace gaitcmp
