#include "core/phase_profile.hpp"

#include <iomanip>

namespace shaker {

PhaseProfile::PhaseProfile(int slots) : slots_(slots) {
  for (auto* v : {&sphere_seconds_, &horizontal_, &vertical_, &with_plate_, &strobe_count_,
                  &strobe_horizontal_, &strobe_vertical_})
    v->assign(slots, 0.0);
}

void PhaseProfile::add_interval(int slot, const KineticIntegrals& d, double duration, int n) {
  sphere_seconds_[slot] += n * duration;
  horizontal_[slot] += d.horizontal_square;
  vertical_[slot] += d.vertical_square;
  with_plate_[slot] += d.with_plate_time;
}

void PhaseProfile::add_strobe(int slot, const State& s) {
  double h2 = 0, v2 = 0;
  for (int i = 0; i < s.size(); ++i) h2 += s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i], v2 += s.vz[i] * s.vz[i];
  strobe_count_[slot] += s.size();
  strobe_horizontal_[slot] += h2;
  strobe_vertical_[slot] += v2;
}

void PhaseProfile::write_csv(std::ostream& out) const {
  out << "phase_start,phase_end,T_H,T_V,P0_with_plate,T_H_at_phase_start,T_V_at_phase_start\n"
      << std::setprecision(10);
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  for (int k = 0; k < slots_; ++k)
    out << double(k) / slots_ << "," << double(k + 1) / slots_ << ","
        << ratio(horizontal_[k], sphere_seconds_[k]) << "," << ratio(2 * vertical_[k], sphere_seconds_[k])
        << "," << ratio(with_plate_[k], sphere_seconds_[k]) << ","
        << ratio(strobe_horizontal_[k], strobe_count_[k]) << ","
        << ratio(2 * strobe_vertical_[k], strobe_count_[k]) << "\n";
}

void PhaseProfile::save(ArchiveWriter& a) const {
  a.put("phase.sphere_seconds", sphere_seconds_), a.put("phase.horizontal", horizontal_);
  a.put("phase.vertical", vertical_), a.put("phase.with_plate", with_plate_);
  a.put("phase.strobe_count", strobe_count_), a.put("phase.strobe_horizontal", strobe_horizontal_);
  a.put("phase.strobe_vertical", strobe_vertical_);
}

void PhaseProfile::load(ArchiveReader& a) {
  a.get("phase.sphere_seconds", sphere_seconds_), a.get("phase.horizontal", horizontal_);
  a.get("phase.vertical", vertical_), a.get("phase.with_plate", with_plate_);
  a.get("phase.strobe_count", strobe_count_), a.get("phase.strobe_horizontal", strobe_horizontal_);
  a.get("phase.strobe_vertical", strobe_vertical_);
  for (auto* v : {&sphere_seconds_, &horizontal_, &vertical_, &with_plate_, &strobe_count_,
                  &strobe_horizontal_, &strobe_vertical_})
    if (v->size() != static_cast<size_t>(slots_)) a.fail("phase profile has the wrong number of slots");
}

}  // namespace shaker
