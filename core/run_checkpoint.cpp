// A run's checkpoint: the header (format, physics version, scene, options), the loop's accumulators, then the
// backend's own state. One list, written by save and read back in the same order by load.
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/run_fields.hpp"
#include "core/run_loop.hpp"

namespace shaker {

namespace {

std::string serialize_scene(const Scene& s) {
  std::string out;
  for (const auto& [k, v] : s.raw) out += k + "=" + v + "\n";
  return out;
}

// Format 9: the layout below (8 stored the rate counters from before the run as doubles, 6 had no cluster
// observer, 5 no such counters, 4 no slot within the cycle). The physics version and the writer's revision
// follow it in the header.
constexpr int kCheckpointFormat = 9;
std::string checkpoint_format() {
  return "shaker checkpoint " + std::to_string(kCheckpointFormat);
}

KineticIntegrals get_integrals(ArchiveReader& a, const char* tag) {
  std::vector<double> v;
  a.get(tag, v);
  KineticIntegrals k;
  if (!k.assign(v)) a.fail(std::string(tag) + " has the wrong length");
  return k;
}

}  // namespace

void RunLoop::save(ArchiveWriter& a) const {
  a.put("format", checkpoint_format());
  a.put("physics", kPhysicsVersion);
  a.put("revision", std::string(git_revision()));
  a.put("scene", serialize_scene(scene));
  a.put("backend", backend.name());
  a.put("command", options.command_line);
  a.put("options", std::vector<double>{options.snapshot_every_cycles, options.checkpoint_every_cycles,
                                       double(options.trace_positions), double(options.trajectory)});
  // The run's start, in the header: resume builds the backend at it, so t0 = backend.time() holds again.
  a.put("start_time", t0);
  a.put("run.next_cycle", next_cycle);
  a.put("run.wall_before", wall_before);
  a.put("run.initial_speed_bound", initial_speed_bound);
  a.put("run.rows", rows);
  a.put("run.integrals_before", integrals_before.values());
  a.put("run.next_slot", next_slot);
  a.put("run.slot_stage", slot_stage);
  a.put("run.partial_cycle", partial_cycle.values());
  a.put("run.partial_zmax", partial_zmax);
  std::vector<std::uint64_t> before;
  for (const WorkRate& rate : work_rates())
    before.push_back(work_before.count(rate.counter) ? work_before.at(rate.counter) : 0);
  a.put("run.work_before", before);
  obs.save(a);
  layer.save(a);
  phases.save(a);
  backend.save(a);
}

void RunLoop::load(ArchiveReader& a) {
  a.get("run.next_cycle", next_cycle);
  a.get("run.wall_before", wall_before);
  a.get("run.initial_speed_bound", initial_speed_bound);
  a.get("run.rows", rows);
  if (next_cycle < 0 || next_cycle > total_cycles || rows.size() != static_cast<size_t>(next_cycle))
    a.fail("run progress disagrees with the scene's cycles");
  integrals_before = get_integrals(a, "run.integrals_before");
  a.get("run.next_slot", next_slot);
  a.get("run.slot_stage", slot_stage);
  if (next_slot < 0 || next_slot >= K || slot_stage < 0 || slot_stage > 2 ||
      ((next_slot > 0 || slot_stage > 0) && next_cycle >= total_cycles))
    a.fail("run slot disagrees with the scene's samples_per_cycle");
  partial_cycle = get_integrals(a, "run.partial_cycle");
  a.get("run.partial_zmax", partial_zmax);
  std::vector<std::uint64_t> before;
  a.get("run.work_before", before);
  if (before.size() != work_rates().size()) a.fail("run work counters have the wrong length");
  work_before.clear();
  for (size_t k = 0; k < before.size(); ++k)
    if (before[k] != 0) work_before[work_rates()[k].counter] = before[k];
  obs.load(a);
  layer.load(a);
  phases.load(a);
  backend.load(a);
  if (!a.at_end()) a.fail("trailing data");
  // The backend must stand where the loop left it: the end of slot next_slot - 1 of cycle next_cycle (the
  // loop's own expression for it), or inside slot next_slot.
  const double expected = t0 + (next_cycle + static_cast<double>(next_slot) / K) * period;
  const double slot_end = t0 + (next_cycle + static_cast<double>(next_slot + 1) / K) * period;
  if (slot_stage == 0 ? backend.time() != expected
                      : !(backend.time() > expected && backend.time() < slot_end))
    a.fail("backend time disagrees with the run's progress");
}

void RunLoop::checkpoint(const std::string& name) const {
  ArchiveWriter a;
  save(a);
  // The previous checkpoint stays in place until the new one is complete (rename is atomic).
  write_atomically(options.out_dir + "/" + name, [&](std::ostream& out) { out << seal(a.bytes()); });
}

void RunLoop::save_for_extension(double wall_seconds) {
  const double saved = wall_before;
  wall_before = wall_seconds;
  checkpoint(kExtendFile);
  wall_before = saved;
}

CheckpointHeader read_checkpoint_header(ArchiveReader& a) {
  CheckpointHeader h;
  std::string format, scene;
  a.get("format", format);
  if (format != checkpoint_format())
    a.fail("its format is '" + format + "', this shaker reads '" + checkpoint_format() +
           "' (the file layout changed; finish the run with the shaker that wrote it)");
  int physics = 0;
  std::string revision;
  a.get("physics", physics);
  a.get("revision", revision);
  if (physics != kPhysicsVersion)
    a.fail("written by revision " + revision + " with physics version " + std::to_string(physics) +
           ", this shaker has physics version " + std::to_string(kPhysicsVersion) +
           " (the dynamics changed, so resuming would not continue the same trajectory; finish the run with "
           "the shaker that wrote it)");
  a.get("scene", scene);
  a.get("backend", h.backend);
  a.get("command", h.command_line);
  std::vector<double> o;
  a.get("options", o);
  if (o.size() != 4) a.fail("options field has the wrong length");
  h.options.snapshot_every_cycles = o[0], h.options.checkpoint_every_cycles = o[1],
  h.options.trace_positions = o[2] != 0, h.options.trajectory = o[3] != 0;
  h.options.command_line = h.command_line;
  a.get("start_time", h.start_time);
  std::istringstream lines(scene);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) h.scene_overrides.push_back(line);
  return h;
}

RunSummary resume_scene(Backend& backend, const Scene& scene, const RunOptions& options,
                        ArchiveReader& rest) {
  RunLoop loop(backend, scene, options);
  loop.load(rest);
  return loop.run();
}

}  // namespace shaker
