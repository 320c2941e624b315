#include "core/drive_protocols.hpp"

#include "core/scene.hpp"

namespace shaker {

namespace {

double amplitude_of(const Scene& s, double gamma) {
  return gamma * s.g / (s.omega() * s.omega());
}

DriveEnvelope constant_drive(const Scene& s) {
  return DriveEnvelope({{0, s.amplitude()}});
}

// The paper's ramp: A/A0 = 1 - (t - t_hold)/tau after a hold at A0, and 0 once it gets there.
DriveEnvelope falling_ramp(const Scene& s) {
  const double A0 = s.amplitude(), t_hold = s.ramp_hold_cycles / s.nu;
  return DriveEnvelope({{0, A0}, {t_hold, A0, 1, -s.tau, t_hold + s.tau}});
}

// Its mirror at the same |dGamma/dt| = Gamma/tau: from ramp_from_Gamma (held until t_hold) up to Gamma,
// held there after.
DriveEnvelope rising_ramp(const Scene& s) {
  const double A0 = s.amplitude(), t_hold = s.ramp_hold_cycles / s.nu;
  const double from = s.Gamma > 0 ? s.ramp_from_Gamma / s.Gamma : 1, top = t_hold + s.tau * (1 - from);
  return DriveEnvelope({{0, A0, from}, {t_hold, A0, from, s.tau, top}, {top, A0}}, top);
}

// Gamma steps at t = (C + 1/4)/nu (C whole cycles), where cos(omega t) = 0: the plate height stays
// continuous and only its velocity jumps.
DriveEnvelope stepped_schedule(const Scene& s) {
  std::vector<EnvelopePiece> pieces;
  double cycles = 0;
  for (const auto& step : s.schedule) {
    pieces.push_back({pieces.empty() ? 0.0 : (cycles + 0.25) / s.nu, amplitude_of(s, step.gamma)});
    cycles += step.cycles;
  }
  return DriveEnvelope(pieces, (cycles + 0.25) / s.nu);
}

}  // namespace

const std::vector<DriveProtocolEntry>& drive_protocols() {
  static const std::vector<DriveProtocolEntry> table = {
      {"constant", "A = A0 throughout", constant_drive},
      {"ramp", "A/A0 = 1 - (t - t_hold)/tau after ramp_hold_cycles at A0 (the paper's)", falling_ramp},
      {"up_ramp", "Gamma rises from ramp_from_Gamma to Gamma at the rate Gamma/tau, after ramp_hold_cycles",
       rising_ramp},
      {"schedule", "Gamma in steps, schedule = Gamma:cycles, ...", stepped_schedule},
  };
  return table;
}

const DriveProtocolEntry* find_drive_protocol(const std::string& name) {
  for (const auto& entry : drive_protocols())
    if (name == entry.name) return &entry;
  return nullptr;
}

std::string drive_protocol_names() {
  std::string names;
  for (const auto& entry : drive_protocols()) names += (names.empty() ? "" : " | ") + std::string(entry.name);
  return names;
}

}  // namespace shaker
