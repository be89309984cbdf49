// Decks (src/io/deck.hpp): the shipped cases load; every bad key, unit or value is an InputError naming the
// file, line, column (or the --set argument) and the key.
#include "core/error.hpp"
#include "io/deck.hpp"

#include <catch2/catch.hpp>
#include <string>

using namespace shockdem;

namespace {

const std::filesystem::path kCases = std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "cases";

// A minimal valid deck; tests replace one line.
std::string deck_text(const std::string& extra_geometry = "", const std::string& diameter = "\"9 um\"") {
    return "[material]\nfile = \"" + std::string(SHOCKDEM_SOURCE_DIR) +
           "/materials/iron.toml\"\n"
           "[geometry]\nsetup = \"flyer_plate\"\nelement_diameter = " +
           diameter + "\nwidth = \"27 um\"\nflyer_length = \"90 um\"\ntarget_length = \"180 um\"\nimpact_speed = \"500 m/s\"\n" +
           extra_geometry +
           "[bond_law]\ndamping_ratio = 0.1\n"
           "[run]\nend_time = \"10 ns\"\nsnapshot_interval = \"5 ns\"\n";
}

io::Deck load(const std::string& text, const std::vector<std::string>& sets = {}) {
    return io::load_deck_string(text, "test.toml", ".", sets);
}

void expect_error(const std::string& text, const std::string& fragment, const std::vector<std::string>& sets = {}) {
    INFO(text);
    try {
        load(text, sets);
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains(fragment));
    }
}

} // namespace

TEST_CASE("the shipped flyer deck is the study's geometry", "[deck]") {
    const io::Deck d = io::load_deck(kCases / "flyer_alpha.toml");
    CHECK(d.geometry.setup == io::SetupKind::FlyerPlate);
    CHECK(d.geometry.element_diameter_m == Approx(9e-6).epsilon(1e-12));
    CHECK(d.geometry.width_m == Approx(27e-6).epsilon(1e-12));
    CHECK(d.geometry.flyer_length_m == Approx(6400e-6).epsilon(1e-12));
    CHECK(d.geometry.target_length_m == Approx(6400e-6).epsilon(1e-12));
    CHECK(d.geometry.impact_speed_m_s == Approx(500.0).epsilon(1e-12));
    CHECK(d.geometry.lattice_angle_deg == 30.0);
    CHECK(d.bond_law.model == io::BondLawKind::UniaxialTabulated);
    CHECK_FALSE(d.material.transition);
    CHECK(d.material.initial_phase().data().rho0_kg_m3 == Approx(7870.0).epsilon(1e-12));
    CHECK(d.run.end_time_s == Approx(1e-6).epsilon(1e-12));
}

TEST_CASE("the shipped rigid-wall deck loads", "[deck]") {
    const io::Deck d = io::load_deck(kCases / "wall_alpha.toml");
    CHECK(d.geometry.setup == io::SetupKind::RigidWall);
    CHECK(d.boundary.left == io::LeftBoundary::Wall);
    CHECK(d.boundary.wall == io::WallKind::Mirror);
    CHECK(d.geometry.thickness_m == d.geometry.element_diameter_m);  // default h = d
    CHECK(d.run.profile_bin_m == Approx(27e-6).epsilon(1e-12));       // default 3 d
}

TEST_CASE("every shipped deck in cases/ loads", "[deck]") {
    std::size_t n = 0;
    for (const auto& e : std::filesystem::directory_iterator(kCases)) {
        if (e.path().extension() != ".toml") continue;
        INFO(e.path().filename().string());
        CHECK_NOTHROW(io::load_deck(e.path()));
        ++n;
    }
    CHECK(n >= 11);  // the 11 decks of cases/ today: a deck that stops loading, or goes missing, fails here
}

TEST_CASE("the free-surface decks: a flyer half the target, the two lattices", "[deck]") {
    // The flyer's release must reach the rear face after P2 (docs/results/free-surface/): a 3 mm flyer, a 6 mm target.
    const io::Deck a = io::load_deck(kCases / "free_surface.toml");
    const io::Deck b = io::load_deck(kCases / "free_surface_flow.toml");
    for (const io::Deck* d : {&a, &b}) {
        CHECK(d->geometry.setup == io::SetupKind::FlyerPlate);
        CHECK(d->geometry.flyer_length_m == Approx(3.0e-3).epsilon(1e-12));
        CHECK(d->geometry.target_length_m == Approx(6.0e-3).epsilon(1e-12));
    }
    CHECK_FALSE(a.bond_law.plastic_relaxation);  // the study's lattice: no strength, no elastic precursor
    CHECK(b.bond_law.plastic_relaxation);
    CHECK(b.bond_law.flow_stress_Pa == Approx(1.0e9).epsilon(1e-12));
}

TEST_CASE("unknown keys name file, line, column and key", "[deck][errors]") {
    expect_error(deck_text("elemnt_diameter = \"9 um\"\n"), "test.toml:10:1: unknown key 'geometry.elemnt_diameter'");
}

TEST_CASE("quantities with the wrong unit or no unit are rejected", "[deck][errors]") {
    expect_error(deck_text("", "\"9 GPa\""), "test.toml:5:20: key 'geometry.element_diameter'");
    expect_error(deck_text("", "\"9 GPa\""), "length");
    expect_error(deck_text("", "9"), "has no unit");
}

TEST_CASE("non-physical values are rejected with the key", "[deck][errors]") {
    expect_error(deck_text("", "\"-9 um\""), "key 'geometry.element_diameter': element diameter must be positive");
    expect_error(deck_text("lattice_angle_deg = 75\n"), "lattice angle must be in [0, 60)");
    const std::string t = deck_text();
    expect_error(t, "Courant number", {"run.courant=0.9"});
    expect_error(t, "damping ratio", {"bond_law.damping_ratio=-0.1"});
    expect_error(t, "unknown value 'gold'", {"bond_law.model=gold"});
}

TEST_CASE("a missing material file is named", "[deck][errors]") {
    std::string t = deck_text();
    t.replace(t.find("materials/iron.toml"), 19, "materials/nope.toml");
    expect_error(t, "material file");
    expect_error(t, "not found");
}

TEST_CASE("command-line overrides (--set) are validated like the file and named in errors", "[deck][set]") {
    const io::Deck d = load(deck_text(), {"geometry.impact_speed=750m/s", "run.courant=0.2"});
    CHECK(d.geometry.impact_speed_m_s == Approx(750.0).epsilon(1e-12));
    CHECK(d.run.courant == 0.2);
    expect_error(deck_text(), "--set geometry.element_diameter=-9um: key 'geometry.element_diameter'",
                 {"geometry.element_diameter=-9um"});
    expect_error(deck_text(), "--set geometry.diamter=9um: unknown key 'geometry.diamter'", {"geometry.diamter=9um"});
    expect_error(deck_text(), "expected key=value", {"geometry.impact_speed"});
}

TEST_CASE("run.load_balance: on by default, off by the key, a boolean only", "[deck][mpi]") {
    CHECK(load(deck_text()).run.load_balance);
    CHECK_FALSE(load(deck_text(), {"run.load_balance=false"}).run.load_balance);
    expect_error(deck_text(), "key 'run.load_balance': expected true or false", {"run.load_balance=2"});
}

TEST_CASE("the [transition] keys are strict and need transition = true", "[deck][transition]") {
    const io::Deck d = io::load_deck(kCases / "flyer_plate.toml");
    CHECK(d.material.transition);
    REQUIRE(d.transition.order.has_value());
    CHECK(*d.transition.order == thermo::KineticsOrder::First);
    CHECK_FALSE(d.transition.tau_s.has_value());  // "d_over_vm"
    CHECK(d.transition.rtol == 1e-6);
    const std::string f = (kCases / "flyer_plate.toml").string();
    const io::Deck fixed = io::load_deck(f, {"transition.tau=9ns", "transition.kinetics_order=2",
                                             "transition.thermal_conductivity=40 W/(m*K)"});
    REQUIRE(fixed.transition.tau_s.has_value());
    CHECK(*fixed.transition.tau_s == Approx(9e-9).epsilon(1e-12));  // unit conversion only
    CHECK(*fixed.transition.order == thermo::KineticsOrder::Second);
    CHECK(*fixed.transition.thermal_conductivity_W_mK == 40.0);
    auto expect_file_error = [&](const std::vector<std::string>& sets, const std::string& fragment) {
        try {
            io::load_deck(f, sets);
            FAIL("no InputError");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains(fragment));
        }
    };
    expect_file_error({"transition.kinetics_order=3"}, "transition.kinetics_order");
    expect_file_error({"transition.tau=-9ns"}, "transition.tau");
    expect_file_error({"transition.tau=9 m/s"}, "transition.tau");
    expect_file_error({"transition.rtol=1"}, "transition.rtol");
    expect_file_error({"transition.thermal_conductivity=80"}, "transition.thermal_conductivity");
    expect_file_error({"transition.tua=9ns"}, "transition.tua");
    expect_file_error({"material.transition=false"}, "applies to material.transition = true only");
    expect_file_error({"material.phase=epsilon"}, "parent phase");
    expect_file_error({"geometry.impact_speed=1e308 m/s"}, "beyond the model's range");
    try {
        io::load_deck(kCases);
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains("is a directory"));
    }
}

TEST_CASE("boundary and set-up combinations are checked", "[deck][errors]") {
    const io::Deck wall = io::load_deck(kCases / "wall_alpha.toml");
    (void)wall;
    const std::string w = (kCases / "wall_alpha.toml").string();
    auto expect_file_error = [&](const std::vector<std::string>& sets, const std::string& fragment) {
        try {
            io::load_deck(w, sets);
            FAIL("no InputError");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains(fragment));
        }
    };
    expect_file_error({"boundary.left=free"}, "setup rigid_wall needs left = \"wall\"");
    expect_file_error({"boundary.wall=sticky"}, "unknown value 'sticky' (one of: reflecting, mirror)");
    expect_file_error({"boundary.piston_speed=1m/s"}, "'piston_speed' applies to left = \"piston\" only");
    const io::Deck piston = load(deck_text(), {"boundary.left=piston", "boundary.piston_speed=250m/s"});
    CHECK(piston.boundary.left == io::LeftBoundary::Piston);
    CHECK(piston.boundary.piston_speed_m_s == Approx(250.0).epsilon(1e-12));
    expect_error(deck_text(), "missing key 'boundary.piston_speed'", {"boundary.left=piston"});
}

TEST_CASE("the flyer plate's interface is contact (the study's) unless the deck bonds it", "[deck]") {
    CHECK_FALSE(load(deck_text()).geometry.bonded_interface);
    CHECK_FALSE(load(deck_text("interface = \"contact\"\n")).geometry.bonded_interface);
    CHECK(load(deck_text("interface = \"bonded\"\n")).geometry.bonded_interface);
    expect_error(deck_text("interface = \"welded\"\n"), "test.toml:10:13: key 'geometry.interface': unknown value 'welded' (one of: contact, bonded)");
    try {
        io::load_deck(kCases / "wall_alpha.toml", {"geometry.interface=bonded"});
        FAIL("no InputError");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains("'interface' applies to setup = \"flyer_plate\" only"));
    }
}

TEST_CASE("the shipped polycrystal decks are the study's models 1 and 2", "[deck][grains]") {
    const io::Deck c = io::load_deck(kCases / "poly_coarse.toml");
    const io::Deck f = io::load_deck(kCases / "poly_fine.toml");
    CHECK(c.geometry.setup == io::SetupKind::Polycrystal);
    CHECK(c.boundary.left == io::LeftBoundary::Wall);  // the polycrystal set-up defaults to the wall
    CHECK(c.grains.count == 94);   // Table 2: 94 grains of 136 um in 3240 um x 540 um
    CHECK(f.grains.count == 384);  // 384 grains of 67.5 um
    CHECK(c.grains.seed == 1);
    CHECK(c.grains.wall_layer_columns == 3);
}

TEST_CASE("the [grains] keys are strict and belong to the polycrystal set-up", "[deck][grains][errors]") {
    expect_error(deck_text() + "[grains]\ncount = 3\n", "applies to geometry.setup = \"polycrystal\" only");
    const auto d = (kCases / "poly_coarse.toml").string();
    for (const auto& [set, fragment] : std::vector<std::pair<std::string, std::string>>{
             {"grains.count=5", "exactly one of 'count' and 'mean_size'"},
             {"grains.mean_size=10um", "below two element diameters"},
             {"grains.filler_ratio=0.15", "filler diameter ratio"},
             {"grains.gap_tolerance=0", "gap tolerance"},
             {"grains.angle_deg=60", "[0, 60)"},
             {"grains.wall_layer_columns=-1", "wall layer columns"},
             {"grains.colour=1", "unknown key 'grains.colour'"}}) {
        INFO(set);
        try {
            io::load_deck(d, {set});
            FAIL("no InputError");
        } catch (const InputError& e) {
            CHECK_THAT(e.what(), Catch::Contains(fragment));
        }
    }
}

TEST_CASE("transition.kinetics_model selects Greeff's law in the deck's material, bad values name the key", "[deck]") {
    const auto flyer = kCases / "flyer_plate.toml";
    CHECK(io::load_deck(flyer).material.data.material.kinetics_law == thermo::KineticsLaw::Relaxation);
    CHECK(io::load_deck(flyer, {"transition.kinetics_model=greeff"}).material.data.material.kinetics_law ==
          thermo::KineticsLaw::Greeff);
    CHECK(io::load_deck(flyer, {"transition.kinetics_model=relaxation"}).material.data.material.kinetics_law ==
          thermo::KineticsLaw::Relaxation);
    auto error = [&](const std::vector<std::string>& sets) {
        try {
            (void)io::load_deck(flyer, sets);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK_THAT(error({"transition.kinetics_model=fast"}), Catch::Contains("transition.kinetics_model"));
    CHECK_THAT(error({"transition.kinetics_model=greeff", "transition.kinetics_order=2"}),
               Catch::Contains("kinetics_order must be 1"));
}
