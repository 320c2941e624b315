// Bulk regression: the gas at Gamma = 2 (T_H, T_V, kurtosis) on both backends and a small layer's
// Gamma_c, against references measured over other seeds (tests/bulk_reference.json, written by
// scripts/bulk_reference). The test's own seeds are disjoint from the reference's, so the difference of
// the two means scatters by sd sqrt(1/n_test + 1/n_reference), sd the measured scatter over seeds; 4 of
// those is the tolerance. It is below 3% of every quantity (checked here), so a 3% change of the
// physics fails. The matched event-driven gas is also held against the soft one: its T_H within the gap
// the accuracy benchmark measures.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

using nlohmann::json;

namespace {
std::string run_command(const std::string& args) {
  std::string out;
  FILE* pipe = popen((std::string(SHAKER_BINARY) + " " + args + " 2>/dev/null").c_str(), "r");
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, pipe)) out.append(buf, n);
  REQUIRE(pclose(pipe) == 0);
  return out;
}

json reference() {
  std::ifstream in(std::string(SHAKER_SOURCE_DIR) + "/tests/bulk_reference.json");
  REQUIRE(in);
  return json::parse(in);
}

// The quantities of one seed, measured exactly as scripts/bulk_reference measures them.
json measure(const json& c, int seed) {
  std::string sets;
  for (const auto& o : c["overrides"]) sets += " --set " + o.get<std::string>();
  std::string options;
  for (const auto& o : c["options"]) options += " " + o.get<std::string>();
  if (c["command"] == "run")
    return json::parse(
        run_command("run default" + options + sets + " --set seed=" + std::to_string(seed) + " --json"));
  const auto dir = std::filesystem::temp_directory_path() / ("shaker_bulk_" + std::to_string(seed));
  std::filesystem::remove_all(dir);
  run_command("sweep default" + options + sets + " --seeds " + std::to_string(seed) + " --jobs 1 --out " +
              dir.string());
  std::ifstream csv(dir / "sweeps.csv");
  std::string header, row;
  std::getline(csv, header), std::getline(csv, row);
  // label,backend,seed,status,Gamma_c,...
  std::istringstream cells(row);
  std::string cell;
  for (int k = 0; k < 5; ++k) std::getline(cells, cell, ',');
  std::filesystem::remove_all(dir);
  return {{"Gamma_c", std::stod(cell)}};
}

// Mean over the case's test seeds of each quantity, checked against the reference.
json check_case(const std::string& name) {
  const json c = reference()["cases"][name];
  json means = json::object();
  const auto seeds = c["test_seeds"].get<std::vector<int>>();
  for (int seed : seeds) {
    const json m = measure(c, seed);
    for (const auto& [q, ref] : c["quantities"].items()) means[q] = means.value(q, 0.0) + m[q].get<double>();
  }
  const double n_test = seeds.size(), n_ref = c["reference_seeds"].size();
  for (const auto& [q, ref] : c["quantities"].items()) {
    const double mean = means[q].get<double>() / n_test, expected = ref["mean"], sd = ref["sd"];
    const double tolerance = 4 * sd * std::sqrt(1 / n_test + 1 / n_ref);
    INFO(name << " " << q << ": " << mean << " over " << n_test << " seeds, reference " << expected << " +- "
              << sd << " (sd over " << n_ref << " seeds), tolerance " << tolerance);
    CHECK(tolerance < 0.03 * std::abs(expected));  // a 3% change would fail
    CHECK(std::abs(mean - expected) < tolerance);
    means[q] = mean;
  }
  return means;
}
}  // namespace

TEST_CASE("bulk regression: the soft gas at Gamma = 2", "[bulk][soft][long]") {
  check_case("soft_gas");
}

TEST_CASE("bulk regression: the event-driven gas at Gamma = 2", "[bulk][ed][long]") {
  check_case("ed_gas");
}

TEST_CASE("bulk regression: a 200-sphere layer's Gamma_c (soft, quick sweep)", "[bulk][soft][sweep][long]") {
  check_case("soft_gamma_c");
}

TEST_CASE("bulk regression: the matched event-driven gas against the soft one", "[bulk][ed][soft]") {
  const json matched = check_case("ed_matched_gas");
  const json soft = reference()["cases"]["soft_gas"]["quantities"];
  // docs/BENCHMARKS.md (observable accuracy): instantaneous collisions with the soft law's restitutions give
  // T_H a few per cent from the soft gas at Gamma = 2; the matched hard gas stays within 6% of it.
  const double ratio = matched["T_H"].get<double>() / soft["T_H"]["mean"].get<double>();
  INFO("T_H matched event-driven / soft = " << ratio);
  CHECK(std::abs(ratio - 1) < 0.06);
}
