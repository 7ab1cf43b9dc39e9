// The feature store of one MicaRL iteration: phi_{i-1}(s) of every state the iteration stored, one
// column each (s' of one step is s of the next, so each state is computed once), for the whole
// iteration: the targets (Eq. 3) and the SGD steps (Eq. 4) of every epoch read it in place.
//
// Its layout is the training kernels': each column has the network's features and then zero rows
// up to a multiple of 16 (whole SIMD packets). It lives in a buffer of huge pages kept from one
// iteration to the next (fresh pages for 10^4 x 10^3 floats each iteration cost as much as the
// products that read them), made at once for the last iteration's width. For --precision bf16 it
// keeps a second copy, the same columns rounded to bf16 and padded to the bf16 kernels' 32 rows.
// What a column holds is MicaRL's business (micarl.cpp); this class only lays them out.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>

#include "micarl/bf16.hpp"
#include "micarl/huge_page_buffer.hpp"

namespace micarl {

class FeatureStore {
 public:
  static constexpr int kPad = 16;  // the rows: a multiple of this
  static Eigen::Index padded(Eigen::Index features) { return (features + kPad - 1) / kPad * kPad; }

  // A new iteration: columns of `features` values (padded), room for `columns` of them. When the
  // buffer must grow, it is made for `final_features` rows (the last iteration's) at once; pages
  // are only touched as they are used. (A fresh buffer is swapped in: a bad_alloc leaves the old one.)
  void start(Eigen::Index features, Eigen::Index columns, Eigen::Index final_features) {
    rows_ = padded(features);
    columns_ = columns;
    if (std::size_t(rows_ * columns_) > floats_.size())
      HugePageBuffer<float>(std::max(rows_, padded(final_features)) * columns_).swap(floats_);
  }
  // Room for at least `columns` columns, the first `used` kept: the room grows by half at least.
  // True when it grew (the caller's per-column arrays follow capacity()).
  bool reserve(Eigen::Index columns, Eigen::Index used) {
    if (columns <= columns_) return false;
    const Eigen::Index grown = std::max<Eigen::Index>(columns, columns_ + columns_ / 2);
    if (std::size_t(rows_ * grown) > floats_.size()) {
      HugePageBuffer<float> bigger(rows_ * grown);
      std::copy(floats_.data(), floats_.data() + rows_ * used, bigger.data());
      floats_.swap(bigger);
    }
    columns_ = grown;
    return true;
  }

  Eigen::Index rows() const { return rows_; }         // features and padding
  Eigen::Index capacity() const { return columns_; }  // columns
  float* column(Eigen::Index c) { return floats_.data() + c * rows_; }
  const float* column(Eigen::Index c) const { return floats_.data() + c * rows_; }
  Eigen::Map<Eigen::MatrixXf> all() { return {floats_.data(), rows_, columns_}; }
  Eigen::Map<const Eigen::MatrixXf> first(Eigen::Index count) const { return {floats_.data(), rows_, count}; }

  // --precision bf16: the first `count` columns rounded to bf16, each padded with zeros to
  // `rows_bf16` (a multiple of 32, at least rows()).
  void round_to_bf16(Eigen::Index rows_bf16, Eigen::Index count) {
    rows_bf16_ = rows_bf16;
    const std::size_t size = static_cast<std::size_t>(rows_bf16_) * count;
    if (size > halves_.size()) HugePageBuffer<bf16>(size).swap(halves_);
    for (Eigen::Index c = 0; c < count; ++c) {
      bf16* out = halves_.data() + c * rows_bf16_;
      to_bf16(column(c), out, rows_);
      std::fill(out + rows_, out + rows_bf16_, bf16(0));
    }
  }
  const bf16* column_bf16(Eigen::Index c) const { return halves_.data() + c * rows_bf16_; }

  // --fan-in: rows [0, head) and [first, first + recent) of the first `count` columns, gathered
  // into columns of head + recent values (a few dozen: the trained block's inputs, which all its
  // products read, in a few MB instead of scattered over the store's).
  void gather_rows(Eigen::Index head, Eigen::Index first, Eigen::Index recent, Eigen::Index count) {
    rows_gathered_ = head + recent;
    gathered_.resize(rows_gathered_, count);
    for (Eigen::Index c = 0; c < count; ++c) {
      gathered_.col(c).head(head) = Eigen::Map<const Eigen::VectorXf>(column(c), head);
      gathered_.col(c).tail(recent) = Eigen::Map<const Eigen::VectorXf>(column(c) + first, recent);
    }
  }
  const float* gathered_column(Eigen::Index c) const { return gathered_.data() + c * rows_gathered_; }

 private:
  HugePageBuffer<float> floats_;
  Eigen::Index rows_ = 0, columns_ = 0;
  HugePageBuffer<bf16> halves_;
  Eigen::Index rows_bf16_ = 0;
  Eigen::MatrixXf gathered_;
  Eigen::Index rows_gathered_ = 0;
};

}  // namespace micarl
