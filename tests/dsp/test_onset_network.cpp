#include <catch2/catch.hpp>

#include "vdrum/dsp/onset_network.hpp"

using vdrum::dsp::OnsetNetwork;

TEST_CASE("model parser gives clear errors", "[dsp]") {
  OnsetNetwork net;
  CHECK_THROWS_WITH(net.parse("", "m"), Catch::Contains("m: line 1: unexpected end of file"));
  CHECK_THROWS_WITH(net.parse("something else", "m"), Catch::Contains("expected 'vdrum-onset-net'"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 7", "m"), Catch::Contains("unsupported format version"));
  CHECK_THROWS_WITH(net.parse("vdrum-onset-net 1\nfeature_version 1\nbands 12", "m"), Catch::Contains("line 3: band count"));
  CHECK_THROWS_AS(net.load("/nonexistent/model.txt"), std::runtime_error);
  CHECK_FALSE(net.loaded());
}
