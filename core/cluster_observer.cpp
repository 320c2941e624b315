#include "core/cluster_observer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/bond_order.hpp"

namespace shaker {

ClusterObserver::ClusterObserver(const Scene& s)
    : R_(s.R),
      box_(s.box_side()),
      reach2_(std::pow(2 * s.R * (1 + kClusterContactTolerance), 2)),
      limit2_(std::pow(s.immobile_displacement * s.R, 2)),
      samples_per_window_(static_cast<int>(std::lround(s.immobile_window_cycles)) * s.samples_per_cycle),
      grid_(s.box_side(), 2.5 * s.R) {}  // a block holds both the bonds (2.1 R) and psi_6's 2.5 R

void ClusterObserver::sample(const State& s, bool cycle_start, const std::vector<unsigned char>& on_plate) {
  const int n = s.size();
  if (ux_.size() != static_cast<size_t>(n)) {  // the first sample (or a layer of another size: afresh)
    in_window_ = 0, was_immobile_.clear();
    for (auto* v : {&ux_, &ref_x_, &origin_x_}) v->assign(s.x.data(), s.x.data() + n);
    for (auto* v : {&uy_, &ref_y_, &origin_y_}) v->assign(s.y.data(), s.y.data() + n);
    max_d2_.assign(n, 0.0f);
    parent_.resize(n), count_.resize(n);
    origin_time_ = s.time;
  } else {
    // Between two samples a sphere moves far less than half the box: the image of the wrapped position
    // nearest the unwrapped one is where it went.
    for (int i = 0; i < n; ++i) {
      ux_[i] += minimum_image(s.x[i] - ux_[i], box_), uy_[i] += minimum_image(s.y[i] - uy_[i], box_);
      const double dx = ux_[i] - ref_x_[i], dy = uy_[i] - ref_y_[i];
      max_d2_[i] = std::max(max_d2_[i], static_cast<float>(dx * dx + dy * dy));
    }
    if (++in_window_ == samples_per_window_) {
      close_window(s, on_plate);
      in_window_ = 0;
      ref_x_ = ux_, ref_y_ = uy_;
      std::fill(max_d2_.begin(), max_d2_.end(), 0.0f);
    }
  }
  if (!cycle_start) return;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double dx = ux_[i] - origin_x_[i], dy = uy_[i] - origin_y_[i], d2 = dx * dx + dy * dy;
    sum += d2, sum2 += d2 * d2;
  }
  const double mean = sum / n, spread = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  msd_.push_back({s.time - origin_time_, mean, spread / std::sqrt(static_cast<double>(n))});
}

int ClusterObserver::root(int i) {
  while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];  // path halving
  return i;
}

void ClusterObserver::close_window(const State& s, const std::vector<unsigned char>& on_plate) {
  const int n = s.size();
  std::vector<unsigned char>& immobile = is_immobile_;
  immobile.resize(n);
  long count = 0, kept = 0, before = 0, riding = 0;
  for (int i = 0; i < n; ++i) {
    immobile[i] = max_d2_[i] < limit2_;
    count += immobile[i];
    riding += immobile[i] & on_plate[i];
    if (!was_immobile_.empty()) before += was_immobile_[i], kept += was_immobile_[i] & immobile[i];
  }
  immobile_.push_back(static_cast<double>(count) / n);
  immobile_with_plate_.push_back(static_cast<double>(riding) / n);
  if (before > 0) persistence_.push_back(static_cast<double>(kept) / before);
  std::iota(parent_.begin(), parent_.end(), 0);
  grid_.bin(s.x.data(), s.y.data(), n);
  const std::vector<int>& cell = grid_.cell_of_particle();
  for (int i = 0; i < n; ++i) {
    if (!immobile[i]) continue;
    grid_.for_each_in_block(cell[i], [&](int j) {
      if (j <= i || !immobile[j]) return;
      const double dx = minimum_image(s.x[j] - s.x[i], box_), dy = minimum_image(s.y[j] - s.y[i], box_);
      if (dx * dx + dy * dy < reach2_) parent_[root(j)] = root(i);
    });
  }
  std::fill(count_.begin(), count_.end(), 0);
  for (int i = 0; i < n; ++i)
    if (immobile[i]) ++count_[root(i)];
  last_sizes_.clear();
  int largest = 0;
  double members = 0;
  if (size_counts_.size() < static_cast<size_t>(n + 1)) size_counts_.resize(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    if (count_[i] == 0) continue;
    largest = std::max(largest, count_[i]);
    if (count_[i] < kMinClusterSize) continue;
    last_sizes_.push_back(count_[i]);
    members += count_[i];
    size_counts_[count_[i]] += 1;
  }
  std::sort(last_sizes_.rbegin(), last_sizes_.rend());
  largest_.push_back(static_cast<double>(largest) / n);
  in_clusters_.push_back(members / n);
  clusters_.push_back(static_cast<double>(last_sizes_.size()));
  membership_.resize(n);
  for (int i = 0; i < n; ++i)
    membership_[i] = !immobile[i] ? kMobile : count_[root(i)] >= kMinClusterSize ? kInCluster : kImmobile;
  if (members > 0) local_order(s);
  std::swap(was_immobile_, is_immobile_);
}

void ClusterObserver::local_order(const State& s) {
  const int n = s.size();
  const double reach2 = 6.25 * R_ * R_;
  const std::vector<int>& cell = grid_.cell_of_particle();
  double psi_in = 0, psi_out = 0, area = 0;
  long in = 0, out = 0;
  for (int i = 0; i < n; ++i) {
    double re = 0, im = 0, length = 0;
    int bonds = 0;
    grid_.for_each_in_block(cell[i], [&](int j) {
      if (j == i) return;
      const double dx = minimum_image(s.x[j] - s.x[i], box_), dy = minimum_image(s.y[j] - s.y[i], box_);
      const double r2 = dx * dx + dy * dy;
      if (r2 >= reach2) return;
      add_psi6_bond(dx, dy, r2, re, im);
      length += std::sqrt(r2), ++bonds;
    });
    if (bonds == 0) continue;
    const double psi = std::hypot(re, im) / bonds;
    if (is_immobile_[i] && count_[root(i)] >= kMinClusterSize) {
      psi_in += psi, ++in;
      const double d = length / bonds;
      area += std::acos(-1.0) / (2 * std::sqrt(3.0)) * (2 * R_ / d) * (2 * R_ / d);
    } else {
      psi_out += psi, ++out;
    }
  }
  if (in > 0) psi6_in_.push_back(psi_in / in), area_in_.push_back(area / in);
  if (out > 0) psi6_out_.push_back(psi_out / out);
}

void ClusterObserver::save(ArchiveWriter& a) const {
  a.put("clusters.in_window", in_window_), a.put("clusters.origin_time", origin_time_);
  for (const auto* v :
       {&ux_, &uy_, &ref_x_, &ref_y_, &origin_x_, &origin_y_, &immobile_, &largest_, &in_clusters_,
        &clusters_, &persistence_, &size_counts_, &immobile_with_plate_, &psi6_in_, &psi6_out_, &area_in_})
    a.put("clusters.series", *v);
  a.put("clusters.max_d2", max_d2_), a.put("clusters.was_immobile", was_immobile_);
  std::vector<double> msd;
  for (const MsdPoint& p : msd_) msd.insert(msd.end(), {p.lag_s, p.msd_m2, p.error_m2});
  a.put("clusters.msd", msd);
}

void ClusterObserver::load(ArchiveReader& a) {
  a.get("clusters.in_window", in_window_), a.get("clusters.origin_time", origin_time_);
  for (auto* v :
       {&ux_, &uy_, &ref_x_, &ref_y_, &origin_x_, &origin_y_, &immobile_, &largest_, &in_clusters_,
        &clusters_, &persistence_, &size_counts_, &immobile_with_plate_, &psi6_in_, &psi6_out_, &area_in_})
    a.get("clusters.series", *v);
  a.get("clusters.max_d2", max_d2_), a.get("clusters.was_immobile", was_immobile_);
  std::vector<double> msd;
  a.get("clusters.msd", msd);
  if (msd.size() % 3 != 0 || in_window_ < 0 || in_window_ >= std::max(1, samples_per_window_))
    a.fail("cluster observer fields disagree");
  const size_t n = ux_.size();
  for (const auto* v : {&uy_, &ref_x_, &ref_y_, &origin_x_, &origin_y_})
    if (v->size() != n) a.fail("cluster observer arrays disagree");
  if (max_d2_.size() != n) a.fail("cluster observer arrays disagree");
  if (!was_immobile_.empty() && was_immobile_.size() != n) a.fail("cluster observer arrays disagree");
  msd_.clear();
  for (size_t k = 0; k < msd.size(); k += 3) msd_.push_back({msd[k], msd[k + 1], msd[k + 2]});
  parent_.resize(n), count_.resize(n);
}

}  // namespace shaker
