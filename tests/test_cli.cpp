// The shaker command as a user meets it: exit statuses, one-line errors, nothing written on bad input.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/build_info.hpp"
#include "core/number_format.hpp"
#include "helpers.hpp"
#include "process_harness.hpp"

using namespace shaker::test;

TEST_CASE("bad input: exit status 2, one line naming the problem, no output directory", "[cli]") {
  std::string out = temp("bad");
  Result r = shell("run default --set rho=1.2 --quiet --out " + out);
  CHECK(r.status == 2);
  CHECK(r.output.find("rho = 1.2") != std::string::npos);
  CHECK(r.output.find("[1e-4, 0.9069)") != std::string::npos);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
  CHECK_FALSE(std::filesystem::exists(out));

  std::string scene = temp("scene.ini");
  std::ofstream(scene) << "N = 10\nnu = -70\n";
  r = shell("run " + scene + " --quiet");
  CHECK(r.status == 2);
  CHECK(r.output.find(scene + ":2: nu = -70: allowed range [0.01, 1e6]") != std::string::npos);

  CHECK(shell("run default --initial /nonexistent.xyz").status == 2);
  // 10^9 averaged cycles died in vector::reserve (exit 1): every averaged slot is kept, so the count is
  // bounded and the memory it needs is estimated up front.
  r = shell("run default --set N=64 --set average_cycles=1e9 --quiet");
  CHECK(r.status == 2);
  CHECK(r.output.find("at most 2e9 are kept") != std::string::npos);
  r = shell("run default --set N=64 --set average_cycles=1e8 --quiet");  // 155 GiB: more than this machine
  CHECK(r.status == 2);
  CHECK(r.output.find("GiB") != std::string::npos);
  // A schedule without protocol = schedule was ignored silently.
  r = shell("run default --set schedule=6:10 --quiet");
  CHECK(r.status == 2);
  CHECK(r.output.find("schedule = 6:10: is read only with protocol = schedule") != std::string::npos);
  r = shell("keys --bogus");
  CHECK(r.status == 2);
  CHECK(r.output.find("allowed: --markdown") != std::string::npos);
  CHECK(shell("frobnicate").status == 2);
  CHECK(shell("run default --no-such-flag").status == 2);
}

TEST_CASE("help answers for every subcommand", "[cli]") {
  Result r = shell("--help");
  CHECK(r.status == 0);
  for (const char* sub : {"run", "init", "laws"}) {
    Result h = shell(std::string(sub) + " --help");
    INFO(sub);
    CHECK(h.status == 0);
    CHECK(h.output.find("--set") != std::string::npos);
    // shaker help SUB is shaker SUB --help, word for word.
    Result same = shell(std::string("help ") + sub);
    CHECK(same.status == 0);
    CHECK(same.output == h.output);
  }
  // One default schedule per subcommand, the one it uses (phase-diagram's help used to state two).
  Result pd = shell("phase-diagram --help");
  CHECK(pd.output.find("25 points") == std::string::npos);
  CHECK(pd.output.find("(default: 1.4,1.2,") != std::string::npos);
  CHECK(shell("sweep --help").output.find("(default: 25 points 6 .. 0.5)") != std::string::npos);
  Result v = shell("--version");
  CHECK(v.status == 0);
  CHECK(v.output.rfind("shaker ", 0) == 0);
  CHECK(v.output.find(shaker::git_revision()) != std::string::npos);
}

TEST_CASE("off a terminal a run prints a plain progress line every --progress-every seconds", "[cli]") {
  // A batch job's log used to show nothing until the end. Here stderr is a pipe, as in a batch job.
  const std::string run = "run default --set N=200 --set equilibrate_cycles=30 --set average_cycles=30 ";
  Result r = shell(run + "--progress-every 0.02");
  REQUIRE(r.status == 0);
  CHECK(r.output.find("progress: cycle ") != std::string::npos);
  CHECK(r.output.find("particle-steps/s") != std::string::npos);
  CHECK(r.output.find("ETA") != std::string::npos);
  CHECK(r.output.find('\r') == std::string::npos);  // plain lines, no terminal rewrites
  CHECK(shell(run + "--progress-every 0").output.find("progress:") == std::string::npos);
  CHECK(shell(run + "--progress-every 0.02 --quiet").output.find("progress:") == std::string::npos);
  Result bad = shell(run + "--progress-every -1");
  CHECK(bad.status == 2);
  CHECK(bad.output.find("allowed range [0, 1e9] s") != std::string::npos);
}

TEST_CASE("progress lines come within a long slot before the first cycle ends", "[cli]") {
  // One slot a cycle of N = 10^5 is 7e7 sphere-steps (about a second): progress used to wait for the cycles'
  // ends, so this one-cycle run printed none (a run at N = 10^7 printed nothing for its first 10 minutes).
  Result r = shell(
      "run default --set N=100000 --set equilibrate_cycles=0 --set average_cycles=1 "
      "--set samples_per_cycle=1 --progress-every 0.05");
  REQUIRE(r.status == 0);
  CHECK(r.output.find("progress: cycle ") != std::string::npos);
}

TEST_CASE("init writes a state that run accepts as --initial", "[cli]") {
  std::string file = temp("init.xyz"), dir = temp("fromstate");
  Result r = shell("init default --set N=64 -o " + file);
  REQUIRE(r.status == 0);
  r = shell("run default --set N=64 --set equilibrate_cycles=1 --set average_cycles=1 --quiet --initial " +
            file + " --out " + dir);
  CHECK(r.status == 0);
  CHECK(std::filesystem::exists(dir + "/summary.json"));
  // A state from another scene is refused.
  r = shell("run default --set N=65 --quiet --initial " + file);
  CHECK(r.status == 2);
  CHECK(r.output.find("N = 65") != std::string::npos);
  // -o is --out here too, as in every subcommand; --output, the older spelling, still works; one of them.
  const std::string same = temp("init_out.xyz"), older = temp("init_output.xyz");
  CHECK(shell("init default --set N=64 --out " + same).status == 0);
  CHECK(shell("init default --set N=64 --output " + older).status == 0);
  CHECK(read_file(same) == read_file(file));
  CHECK(read_file(older) == read_file(file));
  CHECK(shell("init default --set N=64").status == 2);
  CHECK(shell("init default --set N=64 -o " + same + " --output " + older).status == 2);
}

TEST_CASE("laws --json has the keys scripts rely on", "[cli]") {
  Result r = shell("laws default --json");
  CHECK(r.status == 0);
  for (const char* key :
       {"restitution_pair", "restitution_wall", "contact_duration_pair", "contact_duration_wall",
        "tangential_restitution_pair", "tangential_restitution_wall", "\"dt\""})
    CHECK(r.output.find(key) != std::string::npos);
  // The Hertz law: e, t_c and beta by speed, the first row at hertz_speed (1 m/s) equal to the linear law's
  // pair values (the match), more elastic and longer at every slower row; no linear-law numbers.
  const auto linear = nlohmann::json::parse(r.output);
  const auto hertz = nlohmann::json::parse(shell("laws default --set law=hertz --json").output);
  REQUIRE(hertz["by_speed"].size() == 7);
  CHECK(hertz["by_speed"][0]["speed"].get<double>() == 1.0);
  CHECK(hertz["by_speed"][0]["restitution_pair"].get<double>() ==
        Approx(linear["restitution_pair"].get<double>()).epsilon(1e-9));
  CHECK(hertz["by_speed"][0]["contact_duration_pair"].get<double>() ==
        Approx(linear["contact_duration_pair"].get<double>()).epsilon(1e-9));
  for (size_t k = 1; k < 7; ++k) {
    CHECK(hertz["by_speed"][k]["restitution_pair"] > hertz["by_speed"][k - 1]["restitution_pair"]);
    CHECK(hertz["by_speed"][k]["contact_duration_wall"] > hertz["by_speed"][k - 1]["contact_duration_wall"]);
  }
  CHECK_FALSE(hertz.contains("restitution_pair"));
}

namespace {
// The report's marker rows carry each backend's fit and collapse point from its own fit.json, printed as
// core/number_format prints a value with its error. Returns how many backends had a fit.
int marker_rows_from_fit_json(const std::string& dir, const std::string& text) {
  auto cells_of = [&](const std::string& row_prefix) {
    std::vector<std::string> cells;
    const auto start = text.find(row_prefix);
    if (start == std::string::npos) return cells;
    std::istringstream row(text.substr(start, text.find('\n', start) - start));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    return cells;
  };
  const auto linear = cells_of("| linear fit T_H = B(Γ − Γ_c), default window");
  const auto collapse = cells_of("| collapse point: P_0 at half");
  REQUIRE(linear.size() >= 4);  // "", marker, soft, ed
  REQUIRE(collapse.size() >= 4);
  auto printed = [](double value, double error) {
    std::string s = " " + shaker::with_error(value, error) + " (1 seed)";
    return s.replace(s.find("+-"), 2, "±");
  };
  int fitted = 0;
  for (auto [backend, column] : {std::pair{"soft", 2}, std::pair{"ed", 3}}) {
    std::ifstream in(dir + "/" + backend + "/seed_1/fit.json");
    REQUIRE(in);
    const auto fit = nlohmann::json::parse(in);
    INFO(backend << " cells: " << linear[column] << " / " << collapse[column]);
    if (fit["collapse"]["ok"].get<bool>())
      CHECK(collapse[column] ==
            printed(fit["collapse"]["gamma"].get<double>(), fit["collapse"]["gamma_err"].get<double>()) +
                " ");
    if (!fit["fit_ok"].get<bool>()) continue;
    CHECK(linear[column] == printed(fit["gamma_c"].get<double>(), fit["gamma_c_err"].get<double>()) + " ");
    ++fitted;
  }
  return fitted;
}
}  // namespace

TEST_CASE(
    "reproduce --quick on a tiny layer writes the report, the ramps, the maps and every figure with its "
    "caption",
    "[cli][sweep][two_cores]") {
  std::string dir = temp("reproduce");
  Result r = shell(
      "reproduce --quick --jobs 2 --set N=64 --set equilibrate_cycles=2 --set average_cycles=3 --out " + dir);
  INFO(r.output);
  REQUIRE(r.status == 0);
  std::ifstream md(dir + "/docs/RESULTS.md");
  std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  CHECK(marker_rows_from_fit_json(dir, text) > 0);
  // The paper's protocol and claims: a ramp per backend and a 2 x 2 map per backend, each grid point's
  // Gamma_c in the map table from that point's own fit.json.
  for (const char* section : {"## Γ_c, four ways", "## Near and below Γ_c", "## The paper's ramp",
                              "## The paper's two claims", "## Where the paper's"})
    CHECK(text.find(section) != std::string::npos);
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    CHECK(std::filesystem::exists(dir + "/ramp_" + backend + "_tau30/seed_1/fit.json"));
    std::ifstream map(dir + "/plots/" + backend + "_map.csv");
    REQUIRE(map);
    std::string line;
    std::getline(map, line);  // header
    int rows = 0;
    for (; std::getline(map, line); ++rows) {
      std::istringstream cells(line);
      std::string a, b, gamma_c;
      std::getline(cells, a, ','), std::getline(cells, b, ','), std::getline(cells, gamma_c, ',');
      const std::string point = std::string(backend == std::string("soft") ? "gamma_n_" : "e_") + a +
                                (backend == std::string("soft") ? "_gamma_s_" : "_beta_") + b;
      std::ifstream in(dir + "/map_" + backend + "_" + point + "/seed_1/fit.json");
      INFO(point);
      REQUIRE(in);
      const auto fit = nlohmann::json::parse(in);
      if (fit["fit_ok"].get<bool>())
        CHECK(std::stod(gamma_c) == Approx(fit["gamma_c"].get<double>()).epsilon(1e-7));
      else
        CHECK(gamma_c == "nan");
    }
    CHECK(rows == 4);
  }
  // Every figure has a caption: the line after its image is an italic paragraph.
  int figures = 0;
  for (size_t at = text.find("\n!["); at != std::string::npos; at = text.find("\n![", at + 1), ++figures) {
    const size_t caption = text.find("\n\n", at + 1) + 2;
    INFO(text.substr(at, 80));
    CHECK(text.compare(caption, 1, "*") == 0);
  }
  CHECK(figures == 9);
  if (std::system("command -v gnuplot >/dev/null") == 0)
    for (const char* f :
         {"fig1_positions_soft", "fig1_positions_ed", "fig2_temperatures", "fig3_critical",
          "fig4_vx_distribution", "fig5_vz_distribution", "fig6_P0", "ramp_tau", "claims_maps"}) {
      INFO(f);
      CHECK(std::filesystem::file_size(dir + "/docs/figures/" + f + ".png") > 1000);
    }
}

TEST_CASE("a scene that cannot fit in memory is refused up front with the estimate", "[cli]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("not under AddressSanitizer, which reserves more address space than the limit below");
#else
  // N = 10^7 under a 4 GB address-space limit used to abort inside an OpenMP region (soft, exit 134) or
  // print std::bad_alloc (event-driven, exit 1).
  const std::string limit = "ulimit -v 4000000 && ";
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    Result r = shell_line(limit + SHAKER_BINARY + " run default --backend " + backend +
                          " --set N=10000000 --quiet --out " + temp("toolarge"));
    CHECK(r.status == 2);
    CHECK(r.output.find("GiB, more than the") != std::string::npos);
    CHECK(r.output.find("(ulimit -v)") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(temp("toolarge")));
  }
  // Two sweeps at a time count twice.
  Result sweep = shell_line(limit + SHAKER_BINARY + " sweep default --set N=4000000 --seeds 1,2 --jobs 2");
  CHECK(sweep.status == 2);
  CHECK(sweep.output.find("2 at a time") != std::string::npos);
  Result map =
      shell_line(limit + SHAKER_BINARY +
                 " phase-diagram default --set N=4000000 --rho 0.3,0.4 --nu 70 --seeds 1 --jobs 2 --out " +
                 temp("toolarge_map"));
  CHECK(map.status == 2);
  CHECK(map.output.find("2 sweeps at a time") != std::string::npos);
  CHECK(shell_line(limit + SHAKER_BINARY + " compare default --set N=7000000").status == 2);
  // What fits still runs under the same limit.
  CHECK(shell_line(limit + SHAKER_BINARY +
                   " run default --set N=300 --set equilibrate_cycles=1 --set average_cycles=1 --quiet")
            .status == 0);
#endif
}

TEST_CASE("compare prints both collision laws and says when they differ", "[cli]") {
  const std::string args =
      "compare default --set N=300 --set equilibrate_cycles=2 --set average_cycles=2 --quiet";
  Result r = shell(args);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("collision laws") != std::string::npos);
  CHECK(r.output.find("smooth") != std::string::npos);  // the default event-driven law: e = 0.95, smooth
  CHECK(r.output.find("ed remedies") != std::string::npos);
  CHECK(r.output.find("match=soft") != std::string::npos);
  Result matched = shell(args + " --set match=soft");
  REQUIRE(matched.status == 0);
  CHECK(matched.output.find("the two laws differ") == std::string::npos);
}

TEST_CASE("laws --measure integrates the law and agrees with the closed forms", "[cli][law]") {
  Result r = shell("laws default --measure --json");
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.output);
  CHECK(j["measured_restitution_pair"].get<double>() ==
        Approx(j["restitution_pair"].get<double>()).epsilon(0.005));
  CHECK(j["measured_restitution_wall"].get<double>() ==
        Approx(j["restitution_wall"].get<double>()).epsilon(0.005));
  CHECK(j["measured_contact_duration_pair"].get<double>() ==
        Approx(j["contact_duration_pair"].get<double>()).epsilon(0.01));
  CHECK(j["measured_tangential_restitution_wall"].get<double>() ==
        Approx(j["tangential_restitution_wall"].get<double>()).epsilon(0.01));
}

TEST_CASE("event-driven: a slow sphere touching a falling plate leaves it, and a storm names its remedy",
          "[cli]") {
  // With e_wall <= 0.2 a sphere touching the plate at zero relative speed, while the plate fell faster than
  // gravity, met it again at once, forever: the run stopped with an event storm (exit 3).
  for (const char* e_wall : {"0.05", "0.1", "0.2"}) {
    INFO(e_wall);
    CHECK(shell(std::string("run default --backend ed --set e_wall=") + e_wall +
                " --set equilibrate_cycles=20 --set average_cycles=20 --quiet")
              .status == 0);
  }
  // With the minimum rebound at 1e-12 m/s a leaning sphere collapses onto its resting neighbour: the watchdog
  // stops it and names the threshold that ends it (it used to say "raise tc_model or rest_speed" for all).
  Result r = shell(
      "run default --backend ed --set e_wall=0.3 --set rest_speed=1e-12 --set Gamma=0.5 --set "
      "equilibrate_cycles=20 --set average_cycles=20 --quiet");
  CHECK(r.status == 3);
  CHECK(r.output.find("raise rest_speed (now 1e-12 m/s)") != std::string::npos);
}

TEST_CASE("the shipped single_ball scene is the paper's E_1 check: the ball is on its period-one orbit",
          "[cli]") {
  // It started at rest on the plate below Gamma = 1, where a ball at rest stays: E_1 was never measured.
  Result r = shell("run single_ball --backend ed --json --quiet");
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.output);
  CHECK(j["P0_with_plate"].get<double>() == 0);
  CHECK(j["gas_vertical_energy"].get<double>() == Approx(j["E1"].get<double>()).epsilon(1e-3));
}

TEST_CASE("without a plate the layer falls freely: T_V is free fall's, not a watchdog's energy gain",
          "[cli]") {
  // The speed watchdog allowed only what the drive explains, and stopped a plate-less run after 0.44 s.
  // Averaged over [t1, t2], (g t)^2 gives T_V = 2 <v_z^2> = 2 g^2 (t2^3 - t1^3) / (3 (t2 - t1)); the initial
  // speeds (0.05 m/s) add 1e-5 of it, 4e-5 over the sanitizers' half-length run (measured: soft 7.8e-6 and
  // 3.4e-5, event-driven 1.05e-5 and 4.4e-5).
  const int cycles = shaker::test::kSanitized ? 50 : 100;  // each of equilibration and averaging
  const double g = 9.8, t1 = cycles / 70.0, t2 = 2 * cycles / 70.0;
  const double expected = 2 * g * g * (t2 * t2 * t2 - t1 * t1 * t1) / (3 * (t2 - t1));
  for (const char* backend : {"soft", "ed"}) {
    INFO(backend);
    // --quiet: on a slow machine (the sanitizer build on Zen 1) the run outlasts the progress line's first
    // print, which shell() merges into the output that is parsed as JSON.
    Result r = shell(std::string("run default --backend ") + backend + " --set plate=false --set N=200" +
                     " --set equilibrate_cycles=" + std::to_string(cycles) +
                     " --set average_cycles=" + std::to_string(cycles) + " --json --quiet");
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.output);
    CHECK(j["T_V"].get<double>() == Approx(expected).epsilon(1e-4));
  }
}

TEST_CASE("numbers that overflow into a plausible run are refused up front", "[cli]") {
  // dt = 1e-300 overflowed the step count (one step per sample, past the stability limit, exit 0); a state
  // at Time = 1e300 ran no step and printed a result; --snapshot-every 1e30 or inf meant every cycle.
  const std::string state = temp("time_state.xyz"), out = temp("overflow_out");
  REQUIRE(shell("init default -o " + state).status == 0);
  {
    std::ifstream in(state);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto at = text.find("Time=0 ");
    REQUIRE(at != std::string::npos);
    text.replace(at, 7, "Time=1e300 ");
    std::ofstream(state) << text;
  }
  for (const std::string& args :
       {std::string("run default --set dt=1e-300"), "run default --initial " + state,
        std::string("run default --snapshot-every 1e30"), std::string("run default --snapshot-every inf"),
        std::string("run default --checkpoint-every 1e30")}) {
    INFO(args);
    Result r = shell(args + " --quiet --out " + out);
    CHECK(r.status == 2);
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);
    CHECK(r.output.find("allowed range") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  std::filesystem::remove(state);
}

TEST_CASE("summary.json names the revision the binary was built from, dirty or not", "[cli]") {
  // It used to be read at configure time: after a commit and rebuild it still named the old revision, and
  // the checkpoint format (which trusts it) with it. Compared with git when the source is a git checkout.
  const std::string describe =
      std::string("git -C '") + SHAKER_SOURCE_DIR + "' describe --always --dirty --abbrev=12 2>/dev/null";
  FILE* pipe = popen(describe.c_str(), "r");
  char buf[128] = {0};
  const bool got = pipe && std::fgets(buf, sizeof buf, pipe) != nullptr;
  if (pipe) pclose(pipe);
  if (!got) return;  // not a git checkout: the revision is "unknown", nothing to compare
  std::string revision(buf);
  while (!revision.empty() && revision.back() == '\n') revision.pop_back();
  const std::string out = temp("revision");
  REQUIRE(shell("run " + std::string(SHAKER_SOURCE_DIR) + "/scenes/tiny.ini --quiet --out " + out).status ==
          0);
  std::ifstream in(out + "/summary.json");
  const auto j = nlohmann::json::parse(in);
  INFO("a mismatch after a commit or an edit without a rebuild is expected: build, then test");
  CHECK(j.at("build").at("revision").get<std::string>() == revision);
  std::filesystem::remove_all(out);
}

TEST_CASE("messages say what is allowed: +1, 1e309, fractional cycles, a BOM, -o a directory", "[cli]") {
  const std::string quick = " --set N=100 --set equilibrate_cycles=1 --set average_cycles=1 --quiet";
  CHECK(shell("run default --set Gamma=+1" + quick).status == 0);  // "+1" used to be "not a number"
  struct Case {
    std::string args, says;
  };
  for (const Case& c :
       {Case{"run default --set Gamma=1e309", "beyond the range of a double; allowed range"},
        Case{"run default --set rho=abc", "not a number"},
        Case{"run default --set equilibrate_cycles=10.5", "a whole number of cycles"},
        Case{"run default --set average_cycles=2.5", "a whole number of cycles"},
        Case{"init default -o " + std::filesystem::temp_directory_path().string(), "is a directory"}}) {
    INFO(c.args);
    Result r = shell(c.args);
    CHECK(r.status == 2);
    CHECK(r.output.find(c.says) != std::string::npos);
  }
  // A UTF-8 byte-order mark used to turn the first key into an "unknown key" with the mark invisible in it.
  const std::string scene = temp("bom.ini");
  std::ofstream(scene) << "\xEF\xBB\xBFN = 100\nequilibrate_cycles = 1\naverage_cycles = 1\n";
  CHECK(shell("run " + scene + " --quiet").status == 0);
  std::filesystem::remove(scene);
}

TEST_CASE("a run estimated at more than a week is refused up front unless --long", "[cli]") {
  // dt = 1e-20 or Y = 1e16 used to start a run of centuries silently. (average_cycles = 1e9, which died in
  // vector::reserve, is now refused for the slots it would keep: "bad input" above.)
  for (const std::string& args : {std::string("run default --set average_cycles=5e7"),
                                  std::string("run default --backend ed --set average_cycles=5e8 --set "
                                              "samples_per_cycle=2"),
                                  std::string("run default --set Y=1e16 --set average_cycles=100000")}) {
    INFO(args);
    Result r = shell(args + " --quiet");
    CHECK(r.status == 2);
    CHECK(r.output.find("pass --long") != std::string::npos);
  }
}
