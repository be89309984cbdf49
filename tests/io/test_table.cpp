#include "io/table.hpp"

#include <catch2/catch.hpp>
#include <sstream>

using namespace shockdem;

TEST_CASE("CSV output has a header and quotes cells that need it", "[io][table]") {
    io::Table t({"a", "b"});
    t.add_row({"1", "x,y"});
    std::ostringstream s;
    t.print(s, io::TableFormat::Csv);
    CHECK(s.str() == "a,b\n1,\"x,y\"\n");
}

TEST_CASE("human output aligns columns", "[io][table]") {
    io::Table t({"T_K", "p_GPa"});
    t.add_row({"300", "11.15"});
    std::ostringstream s;
    t.print(s, io::TableFormat::Human);
    CHECK(s.str() == "T_K  p_GPa\n---  -----\n300  11.15\n");
}
