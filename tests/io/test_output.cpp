// HDF5 output, XDMF index, time series and checkpoint archives (src/io/hdf5_*, xdmf_writer, timeseries_writer,
// checkpoint_archive): round trips are bit-exact, a crashed run's index is readable, bad files give one line.
#include "core/error.hpp"
#include "io/checkpoint_archive.hpp"
#include "io/hdf5_file.hpp"
#include "io/hdf5_snapshot_writer.hpp"
#include "io/timeseries_writer.hpp"
#include "io/xdmf_writer.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

using namespace shockdem;

namespace {

std::filesystem::path scratch(const std::string& name) {
    const auto d = std::filesystem::temp_directory_path() / ("shockdem_test_output_" + std::to_string(::getpid())) / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A state with every kind of value the checkpoint holds; serialize() names each once for both directions.
struct ToyState {
    std::vector<double> x;
    std::vector<std::int32_t> body;
    std::vector<std::uint32_t> pair_i;
    std::vector<std::int64_t> id;
    double time = 0;
    std::int64_t step = 0;
    std::string note;
};
template <class Archive>
void serialize(Archive& ar, ToyState& s) {
    ar("x", s.x);
    ar("body", s.body);
    ar("pairs/i", s.pair_i);
    ar("id", s.id);
    ar("time", s.time);
    ar("step", s.step);
    ar("note", s.note);
}

} // namespace

TEST_CASE("HDF5 datasets and attributes round-trip bit-exactly", "[output][hdf5]") {
    const auto dir = scratch("roundtrip");
    const std::vector<double> v = {0.1, -1e-300, std::numeric_limits<double>::denorm_min(), 1.0 / 3.0, 6.02214076e23};
    const std::vector<std::int64_t> ids = {7, -3, std::numeric_limits<std::int64_t>::max()};
    {
        auto f = io::h5::File::create(dir / "a.h5");
        f.write<double>("/g/sub/v", v);
        f.write<std::int64_t>("/ids", ids);
        f.set_attribute("/g", "t", 1.25e-7);
        f.set_attribute("/", "label", std::string("flyer"));
        for (int k = 0; k < 300; ++k) f.append("/series/e", 0.5 * k);  // crosses one chunk (256)
        f.flush();
    }
    auto f = io::h5::File::open_read(dir / "a.h5");
    CHECK(same_bits(f.read<double>("/g/sub/v"), v));
    CHECK(f.read<std::int64_t>("/ids") == ids);
    CHECK(f.attribute_double("/g", "t") == 1.25e-7);
    CHECK(f.attribute_string("/", "label") == "flyer");
    const auto e = f.read<double>("/series/e");
    REQUIRE(e.size() == 300);
    CHECK(e[299] == 149.5);
    CHECK_FALSE(f.exists("/nope/deeper"));
}

TEST_CASE("unreadable HDF5 files give one line naming the file and the reason", "[output][hdf5][errors]") {
    const auto dir = scratch("bad");
    CHECK_THROWS_WITH(io::h5::File::open_read(dir / "missing.h5"), Catch::Contains("missing.h5: no such file"));
    {
        std::ofstream(dir / "text.h5") << "this is not HDF5\n";
    }
    CHECK_THROWS_AS(io::h5::File::open_read(dir / "text.h5"), InputError);
    CHECK_THROWS_WITH(io::h5::File::open_read(dir / "text.h5"), Catch::Contains("text.h5: not an HDF5 file"));
    // A truncated checkpoint: valid superblock, data cut off.
    {
        io::CheckpointWriter w(dir / "ck.h5");
        ToyState s{std::vector<double>(50000, 1.0), {1}, {2}, {3}, 0.5, 9, "x"};
        serialize(w, s);
        w.commit();
    }
    std::filesystem::resize_file(dir / "ck.h5", 4096);
    ToyState back;
    try {
        io::CheckpointReader r(dir / "ck.h5");
        serialize(r, back);
        FAIL("truncated checkpoint was read");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains("ck.h5"));
        CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
}

TEST_CASE("checkpoint archives: one serialize() writes and reads every value bit-exactly", "[output][checkpoint]") {
    const auto dir = scratch("ckpt");
    ToyState s;
    for (int i = 0; i < 1000; ++i) s.x.push_back(std::sin(0.37 * i) * 1e-3);
    s.body = {0, 1, 1, -1};
    s.pair_i = {0, 4000000000u};
    s.id = {1LL << 40, 2};
    s.time = 1.0e-6 / 3.0;
    s.step = 123456789012LL;
    s.note = "deck text\nwith lines";
    {
        io::CheckpointWriter w(dir / "c.h5");
        serialize(w, s);
        w.commit();
    }
    CHECK_FALSE(std::filesystem::exists(dir / "c.h5.tmp"));
    ToyState r;
    io::CheckpointReader rd(dir / "c.h5");
    serialize(rd, r);
    CHECK(same_bits(r.x, s.x));
    CHECK(r.body == s.body);
    CHECK(r.pair_i == s.pair_i);
    CHECK(r.id == s.id);
    CHECK(std::memcmp(&r.time, &s.time, sizeof(double)) == 0);
    CHECK(r.step == s.step);
    CHECK(r.note == s.note);
}

TEST_CASE("a checkpoint missing a dataset names it", "[output][checkpoint][errors]") {
    const auto dir = scratch("ckpt_missing");
    {
        auto f = io::h5::File::create(dir / "c.h5");
        std::int64_t step = 3;
        f.write<std::int64_t>("/step", std::span<const std::int64_t>(&step, 1));
    }
    ToyState r;
    io::CheckpointReader rd(dir / "c.h5");
    CHECK_THROWS_WITH(serialize(rd, r), Catch::Contains("c.h5: checkpoint has no dataset /x"));
}

TEST_CASE("snapshot series: one file per snapshot, XDMF rewritten each time, resumable", "[output][xdmf]") {
    const auto dir = scratch("snapshots");
    io::SnapshotSeries s(dir, "particles");
    const std::vector<double> x = {1e-6, 2e-6, 3e-6}, y = {0, 1e-6, 0}, vx = {1, 2, 3}, vy = {0, 0, 0}, p = {1e9, 2e9, 3e9};
    const std::vector<double> px = {1.5e-6, 4.5e-6}, pu = {2, 3};
    const std::vector<std::int64_t> id = {10, 11, 12};
    for (int k = 0; k < 3; ++k) {
        io::SnapshotData d;
        d.time_s = 1e-8 * k;
        d.step = 100 * k;
        d.x = x;
        d.y = y;
        d.vx = vx;
        d.vy = vy;
        d.fields = {{"pressure_Pa", p}};
        d.int_fields = {{"id", id}};
        d.profile = {{"profile/x_m", px}, {"profile/up_m_s", pu}};
        s.write(d);
        // After every snapshot the index lists exactly the snapshots written so far.
        std::ifstream in(s.xdmf_path());
        std::stringstream ss;
        ss << in.rdbuf();
        const std::string doc = ss.str();
        std::size_t grids = 0;
        for (std::size_t pos = 0; (pos = doc.find("<Grid Name=\"snapshot_", pos)) != std::string::npos; ++pos) ++grids;
        CHECK(grids == static_cast<std::size_t>(k + 1));
    }
    const std::string doc = io::xdmf_document(s.index());
    CHECK_THAT(doc, Catch::Contains("CollectionType=\"Temporal\""));
    CHECK_THAT(doc, Catch::Contains("TopologyType=\"Polyvertex\" NumberOfElements=\"3\""));
    CHECK_THAT(doc, Catch::Contains("GeometryType=\"XY\""));
    CHECK_THAT(doc, Catch::Contains("particles_000002.h5:/particles/pressure_Pa"));
    CHECK_THAT(doc, Catch::Contains("<Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">"));
    CHECK_THAT(doc, Catch::Contains("NumberType=\"Int\" Precision=\"8\""));
    CHECK_THAT(doc, Catch::Contains("<Time Value=\"2e-08\"/>"));
    auto f = io::h5::File::open_read(s.file_of(1));
    CHECK(f.read<std::int64_t>("/particles/id") == id);
    CHECK(f.shape("/particles/xy") == std::vector<std::size_t>{3, 2});
    CHECK(f.read<double>("/profile/up_m_s") == pu);
    CHECK(f.attribute_int("/", "step") == 100);
    // A restart rebuilds the same index from the files.
    io::SnapshotSeries again(dir, "particles");
    again.resume(3);
    CHECK(io::xdmf_document(again.index()) == doc);
}

TEST_CASE("h5dump reads a snapshot file (no ParaView needed)", "[output][h5dump]") {
    if (std::system("command -v h5dump >/dev/null 2>&1") != 0) {
        WARN("h5dump not installed (Debian hdf5-tools): skipped");
        return;
    }
    const auto dir = scratch("h5dump");
    io::SnapshotSeries s(dir, "particles");
    const std::vector<double> x = {1, 2}, z = {0, 0};
    const std::vector<std::int64_t> id = {5, 6};
    io::SnapshotData d;
    d.x = x;
    d.y = z;
    d.vx = z;
    d.vy = z;
    d.int_fields = {{"id", id}};
    s.write(d);
    const auto out = dir / "dump.txt";
    const std::string cmd = "h5dump -d /particles/id '" + s.file_of(0).string() + "' > '" + out.string() + "' 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out);
    std::stringstream ss;
    ss << in.rdbuf();
    CHECK_THAT(ss.str(), Catch::Contains("DATASET \"/particles/id\""));
    CHECK_THAT(ss.str(), Catch::Contains("5, 6"));
}

TEST_CASE("time series: header, rows flushed, restart drops rows after the checkpoint", "[output][timeseries]") {
    const auto dir = scratch("ts");
    const std::vector<std::string> cols = {"step", "E"};
    {
        io::TimeSeriesWriter w(dir / "t.csv", cols);
        for (int s = 0; s <= 40; s += 10) w.append({double(s), 0.1 * s});
        // Flushed: readable while the writer is alive.
        std::ifstream in(dir / "t.csv");
        std::string line;
        int n = 0;
        while (std::getline(in, line)) ++n;
        CHECK(n == 6);
    }
    {
        auto w = io::TimeSeriesWriter::resume(dir / "t.csv", cols, 20);
        w.append({30, 3.0000000000000004});
    }
    std::ifstream in(dir / "t.csv");
    std::stringstream ss;
    ss << in.rdbuf();
    CHECK(ss.str() == "step,E\n0,0\n10,1\n20,2\n30,3.0000000000000004\n");
    CHECK_THROWS_AS(io::TimeSeriesWriter::resume(dir / "t.csv", {"step", "F"}, 20), InputError);
}
