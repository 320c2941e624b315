// The soft backend's checkpoint: every array and counter the next step reads, bit for bit, and the
// neighbour list in its order (the force sums follow it), each field tagged and checked on load.
#include <string>
#include <type_traits>
#include <vector>

#include "core/archive.hpp"
#include "softsphere/soft_engine.hpp"

namespace shaker {

// Real arrays are written as double, so a checkpoint has one format whatever the precision; a mixed run's
// floats come back exactly.
template <class Real>
void SoftSphereEngine<Real>::save(ArchiveWriter& a) const {
  a.put("soft.n", n_);
  a.put("soft.time", time_);
  a.put("soft.pending_kick", pending_kick_);
  a.put("soft.steps", steps_);
  for_each_archived(*this, cur_, [&](const char* tag, const auto& v) {
    if constexpr (std::is_same_v<typename std::decay_t<decltype(v)>::value_type, double>)
      a.put(tag, v);
    else
      a.put(tag, std::vector<double>(v.begin(), v.end()));
  });
  // The list's image shifts as their translations (the format before the one-byte codes).
  std::vector<double> shift_x(list_.image.size()), shift_y(list_.image.size());
  for (int p = 0; p < list_.size(); ++p) shift_x[p] = list_.shift_x(p), shift_y[p] = list_.shift_y(p);
  a.put("soft.shift_x", shift_x);
  a.put("soft.shift_y", shift_y);
  a.put("soft.id", id_);
  a.put("soft.row_pairs", list_.row_pairs);
  a.put("soft.row_slots", list_.row_slots);
  a.put("soft.pair_i", list_.pair_i);
  a.put("soft.pair_j", list_.pair_j);
  a.put("soft.counters", std::vector<long long>{rebuilds_, pair_contact_steps_, wall_contact_steps_});
  a.put("soft.deepest", std::vector<double>{deepest_overlap_, deepest_time_});
  a.put("soft.deepest_ids", std::vector<int>{deepest_particle_, deepest_partner_});
  a.put("soft.integrals", integrals_.values());
}

template <class Real>
void SoftSphereEngine<Real>::load(ArchiveReader& a) {
  int n = 0;
  a.get("soft.n", n);
  if (n != n_) a.fail("sphere count differs from the scene's");
  a.get("soft.time", time_);
  a.get("soft.pending_kick", pending_kick_);
  a.get("soft.steps", steps_);
  cur_ = 0;
  for_each_archived(*this, 0, [&](const char* tag, auto& v) {
    std::vector<double> values;
    a.get(tag, values);
    if (static_cast<int>(values.size()) != n_) a.fail(std::string(tag) + " has the wrong length");
    v.assign(values.begin(), values.end());
  });
  std::vector<double> shift_x, shift_y;
  a.get("soft.shift_x", shift_x);
  a.get("soft.shift_y", shift_y);
  a.get("soft.id", id_);
  if (static_cast<int>(id_.size()) != n_) a.fail("soft.id has the wrong length");
  {
    std::vector<char> seen(n_, 0);
    for (int i : id_) {
      if (i < 0 || i >= n_ || seen[i]) a.fail("soft.id is not a permutation");
      seen[i] = 1;
    }
  }
  VerletList& l = list_;
  a.get("soft.row_pairs", l.row_pairs);
  a.get("soft.row_slots", l.row_slots);
  a.get("soft.pair_i", l.pair_i);
  a.get("soft.pair_j", l.pair_j);
  if (l.pair_i.size() != l.pair_j.size() || l.pair_i.size() != shift_x.size() ||
      shift_x.size() != shift_y.size())
    a.fail("neighbour list fields disagree in length");
  l.set_box(box_);
  l.image.resize(shift_x.size());
  for (size_t k = 0; k < shift_x.size(); ++k) {
    l.image[k] = VerletList::image_code(shift_x[k], shift_y[k]);
    if (shift_x[k] != l.image_x[l.image[k]] || shift_y[k] != l.image_y[l.image[k]])
      a.fail("neighbour list shift is not a box translation");
  }
  for (size_t k = 0; k < l.pair_i.size(); ++k)
    if (l.pair_i[k] < 0 || l.pair_i[k] >= n_ || l.pair_j[k] < 0 || l.pair_j[k] >= n_)
      a.fail("neighbour index out of range");
  if (l.row_pairs.size() != l.row_slots.size()) a.fail("row fields disagree in length");
  for (size_t r = 0; r < l.row_pairs.size(); ++r)
    if (l.row_pairs[r] < (r ? l.row_pairs[r - 1] : 0) || l.row_pairs[r] > static_cast<int>(l.pair_i.size()) ||
        l.row_slots[r] < (r ? l.row_slots[r - 1] : 0) || l.row_slots[r] > n_)
      a.fail("row fields out of order or range");
  std::vector<long long> c;
  a.get("soft.counters", c);
  std::vector<double> d;
  a.get("soft.deepest", d);
  std::vector<int> ids;
  a.get("soft.deepest_ids", ids);
  std::vector<double> sums;
  a.get("soft.integrals", sums);
  if (!integrals_.assign(sums)) a.fail("soft.integrals has the wrong length");
  if (c.size() != 3 || d.size() != 2 || ids.size() != 2) a.fail("counter fields have the wrong length");
  rebuilds_ = c[0], pair_contact_steps_ = c[1], wall_contact_steps_ = c[2];
  deepest_overlap_ = d[0], deepest_time_ = d[1], deepest_particle_ = ids[0], deepest_partner_ = ids[1];
  for (auto* buffer : {&ax_[1], &ay_[1], &az_[1], &alpha_x_[1], &alpha_y_[1], &alpha_z_[1]})
    buffer->assign(n_, 0.0);
  if (threads_ > 1) prepare_bands();
  sync_time_ = -1;
}

template void SoftSphereEngine<double>::save(ArchiveWriter&) const;
template void SoftSphereEngine<double>::load(ArchiveReader&);
template void SoftSphereEngine<float>::save(ArchiveWriter&) const;
template void SoftSphereEngine<float>::load(ArchiveReader&);

}  // namespace shaker
