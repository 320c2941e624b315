#include "core/run_fields.hpp"

#include <sstream>

#include "core/archive.hpp"

namespace shaker {

namespace {
// A field stored in RunSummary (value and storage from one member expression).
#define SHAKER_STORED(json, csv, member)                                                             \
  RunField {                                                                                         \
    json, csv, [](const RunSummary& r) { return r.member; }, [](RunSummary& r) { return &r.member; } \
  }
#define SHAKER_DERIVED(json, csv, expression)                          \
  RunField {                                                           \
    json, csv, [](const RunSummary& r) { return expression; }, nullptr \
  }
}  // namespace

const std::vector<RunField>& run_fields() {
  static const std::vector<RunField> fields = {
      SHAKER_STORED("T_H", "T_H", T_H.value),
      SHAKER_STORED("T_H_err", "T_H_err", T_H.error),
      SHAKER_STORED("T_V", "T_V", T_V.value),
      SHAKER_STORED("T_V_err", "T_V_err", T_V.error),
      SHAKER_DERIVED("T_H_over_T_V", "T_H_over_T_V", temperature_ratio(r)),
      SHAKER_STORED("kurtosis", "kurtosis", kurtosis.value),
      SHAKER_STORED("kurtosis_err", "kurtosis_err", kurtosis.error),
      SHAKER_STORED("P0_with_plate", "P0_with_plate", with_plate.value),
      SHAKER_STORED("P0_with_plate_err", "P0_err", with_plate.error),
      SHAKER_DERIVED("gas_fraction", "gas_fraction", 1 - r.with_plate.value),
      SHAKER_STORED("P0_susceptibility", "P0_susceptibility", with_plate_susceptibility.value),
      SHAKER_STORED("P0_susceptibility_err", "P0_susceptibility_err", with_plate_susceptibility.error),
      SHAKER_STORED("slow_fraction", "slow_fraction", slow.value),
      SHAKER_STORED("slow_fraction_err", "slow_fraction_err", slow.error),
      SHAKER_STORED("immobile_fraction", "immobile_fraction", immobile.value),
      SHAKER_STORED("immobile_fraction_err", "immobile_fraction_err", immobile.error),
      SHAKER_STORED("largest_cluster_fraction", "largest_cluster_fraction", largest_cluster.value),
      SHAKER_STORED("largest_cluster_fraction_err", "largest_cluster_fraction_err", largest_cluster.error),
      SHAKER_STORED("in_clusters_fraction", "in_clusters_fraction", in_clusters.value),
      SHAKER_STORED("in_clusters_fraction_err", "in_clusters_fraction_err", in_clusters.error),
      SHAKER_STORED("clusters_per_window", "clusters_per_window", clusters.value),
      SHAKER_STORED("clusters_per_window_err", "clusters_per_window_err", clusters.error),
      SHAKER_STORED("immobile_with_plate_fraction", "immobile_with_plate_fraction",
                    immobile_with_plate.value),
      SHAKER_STORED("immobile_with_plate_fraction_err", "immobile_with_plate_fraction_err",
                    immobile_with_plate.error),
      SHAKER_STORED("immobile_persistence", "immobile_persistence", immobile_persistence.value),
      SHAKER_STORED("immobile_persistence_err", "immobile_persistence_err", immobile_persistence.error),
      SHAKER_STORED("cluster_psi6", "cluster_psi6", cluster_psi6.value),
      SHAKER_STORED("cluster_psi6_err", "cluster_psi6_err", cluster_psi6.error),
      SHAKER_STORED("outside_psi6", "outside_psi6", outside_psi6.value),
      SHAKER_STORED("outside_psi6_err", "outside_psi6_err", outside_psi6.error),
      SHAKER_STORED("cluster_area_fraction", "cluster_area_fraction", cluster_area_fraction.value),
      SHAKER_STORED("cluster_area_fraction_err", "cluster_area_fraction_err", cluster_area_fraction.error),
      SHAKER_STORED("hexagonal_fraction", "hexagonal_fraction", hexagonal.value),
      SHAKER_STORED("hexagonal_fraction_err", "hexagonal_fraction_err", hexagonal.error),
      SHAKER_STORED("gas_vertical_energy", "gas_vertical_energy", gas_vertical_energy.value),
      SHAKER_STORED("gas_vertical_energy_err", "gas_vertical_energy_err", gas_vertical_energy.error),
      SHAKER_STORED("E1", "E1", single_ball_energy),
      SHAKER_STORED("max_height_m", "max_height_m", max_height),
      SHAKER_STORED("wall_seconds", "wall_seconds", wall_seconds),
      SHAKER_STORED("Gamma", nullptr, gamma),
      SHAKER_STORED("simulated_seconds", nullptr, simulated_seconds),
  };
  return fields;
}

#undef SHAKER_STORED
#undef SHAKER_DERIVED

const std::vector<WorkRate>& work_rates() {
  static const std::vector<WorkRate> rates = {
      {"particle_steps", "particle-steps/s", "particle_steps_per_second"},
      {"events", "events/s", "events_per_second"},
      {"collisions", "collisions/s", "collisions_per_second"},
  };
  return rates;
}

std::vector<std::pair<WorkRate, double>> measured_rates(const Counters& counters, double wall_seconds) {
  std::vector<std::pair<WorkRate, double>> out;
  for (const WorkRate& rate : work_rates())
    if (auto it = counters.find(rate.counter); it != counters.end() && wall_seconds > 0) {
      const auto before = counters.find(std::string(rate.counter) + "_before_run");
      const std::uint64_t earlier = before == counters.end() ? 0 : before->second;
      out.emplace_back(rate, double(it->second - earlier) / wall_seconds);
    }
  return out;
}

std::vector<std::pair<std::string, double>> remedy_fractions(const Measures& diagnostics) {
  std::vector<std::pair<std::string, double>> out;
  const std::string prefix = "remedy_", suffix = "_fraction";
  for (const auto& [name, value] : diagnostics)
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() + suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.emplace_back(name.substr(prefix.size(), name.size() - prefix.size() - suffix.size()), value);
  return out;
}

std::vector<std::string> remedy_warnings(const Measures& diagnostics) {
  std::vector<std::string> lines;
  for (const auto& [remedy, share] : remedy_fractions(diagnostics))
    if (share > 0.01) {
      std::ostringstream line;
      line.precision(3);
      line << "warning: the " << remedy << " remedy touched " << 100 * share
           << "% of the collisions it could (above 1%): the result depends on it (docs/MODEL.md)";
      lines.push_back(line.str());
    }
  return lines;
}

std::string sweep_csv_header() {
  std::string header = "Gamma";
  for (const RunField& f : run_fields())
    if (f.csv) header += std::string(",") + f.csv;
  return header + "\n";
}

std::string sweep_csv_row(double gamma, const RunSummary& r) {
  std::ostringstream out;
  out.precision(8);
  out << gamma;
  for (const RunField& f : run_fields())
    if (f.csv) out << "," << f.value(r);
  out << "\n";
  return out.str();
}

namespace {
void put_histogram(ArchiveWriter& a, const Histogram& h) {
  a.put("centres", h.centres);
  a.put("density", h.density);
}
void get_histogram(ArchiveReader& a, Histogram& h) {
  a.get("centres", h.centres);
  a.get("density", h.density);
}

}  // namespace

namespace {
template <class Value>
void put_named(ArchiveWriter& a, const char* tag, const std::map<std::string, Value>& values) {
  a.put(tag, static_cast<std::uint64_t>(values.size()));
  for (const auto& [name, value] : values) {
    a.put("name", name);
    a.put("value", value);
  }
}
template <class Value>
void get_named(ArchiveReader& a, const char* tag, std::map<std::string, Value>& values) {
  std::uint64_t n = 0;
  a.get(tag, n);
  if (n > 4096) a.fail(std::string(tag) + ": more names than any backend has");
  values.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    std::string name;
    Value value{};
    a.get("name", name);
    a.get("value", value);
    values[name] = value;
  }
}
}  // namespace

void put_run_summary(ArchiveWriter& a, const RunSummary& s) {
  for (const RunField& f : run_fields())
    if (f.storage) a.put("field", *f.storage(const_cast<RunSummary&>(s)));
  a.put("samples", s.samples);
  put_histogram(a, s.vx_histogram);
  put_histogram(a, s.vz_histogram);
  put_named(a, "counters", s.counters);
  put_named(a, "diagnostics", s.diagnostics);
  put_named(a, "law", s.law);
}
void get_run_summary(ArchiveReader& a, RunSummary& s) {
  for (const RunField& f : run_fields())
    if (f.storage) a.get("field", *f.storage(s));
  a.get("samples", s.samples);
  get_histogram(a, s.vx_histogram);
  get_histogram(a, s.vz_histogram);
  get_named(a, "counters", s.counters);
  get_named(a, "diagnostics", s.diagnostics);
  get_named(a, "law", s.law);
}

}  // namespace shaker
