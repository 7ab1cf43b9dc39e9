// Training's products, chosen at one place: which code computes delta at the stored states (for
// the targets of Eq. 3) and one SGD step on the loss of Eq. 4 followed by Adam's update, for the
// block being trained (DeltaModel). MicaRL's iteration (micarl.cpp) calls these two and nothing
// else of the kernels; the path is fixed for the whole run:
//
//   reference  the plain formula: DeltaModel::loss_and_gradient (Eigen's products, or the portable
//              kernels of micarl_kernels.hpp when the block is narrow), then Adam::step. The tests
//              compare every other path with it (tests/test_kernels.cpp, tests/test_kernels_bf16.cpp).
//   fused      builds with AVX-512 (MICARL_AVX512_KERNELS): the same products by the hand-written
//              kernels of micarl_kernels_avx512.cpp, F's gradient going from the product's registers
//              straight into Adam's update (DeltaModel::train_step): bit for bit the reference's result.
//              With --fan-in the block's few dozen input rows of every stored state are gathered
//              once per iteration (FeatureStore::gather_rows) and its products read them there:
//              the same sums on the same values, from a few MB instead of the whole store.
//   bf16       --precision bf16 (builds with AVX512_BF16): the products on the store's bf16 copy and
//              the weights rounded to bf16, float sums (DeltaModel::train_step_bf16, values_bf16);
//              with --fan-in, the delta head's products over every feature (the block's own rows
//              stay float).
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "micarl/bf16.hpp"
#include "micarl/delta_model.hpp"
#include "micarl/feature_store.hpp"
#include "micarl/micarl_kernels.hpp"
#include "optim/adam.hpp"

namespace micarl {

class DeltaProducts {
 public:
  enum class Path { reference, fused, bf16 };
  explicit DeltaProducts(bool bf16 = false)
      : path_(bf16 ? Path::bf16 : kernels::kHandKernels ? Path::fused : Path::reference) {}
  Path path() const { return path_; }

  // Once per iteration, after the block's initial weights are set and before its first epoch: for
  // bf16, the store's first `states` columns and F are rounded (the initialisation read the floats).
  // With a fan-in and the AVX-512 kernels, the block's input rows of those columns are gathered
  // (FeatureStore::gather_rows), and its products read them there.
  void start_iteration(DeltaModel<float>& model, const float* theta, FeatureStore& store, int states) {
    gathered_ = path_ != Path::reference && !model.reads_all();
    if (gathered_) {
      const BlockInputs& in = model.block_inputs();
      store.gather_rows(in.head, in.recent_first, in.recent, states);
    }
    if (path_ != Path::bf16) return;
    store.round_to_bf16(model.rows_bf16(), states);
    model.round_weights(theta);
  }

  // delta(s, .) at the stored states [0, states) into out (A x states).
  void values(DeltaModel<float>& model, const float* theta, const FeatureStore& store, int states,
              Eigen::Ref<Eigen::MatrixXf> out) {
    // States per product: with the AVX-512 kernels (float or bf16), 64 (a chunk of rows of 64
    // columns stays in the second-level cache while every weight column reads it, so the store
    // streams from memory once); for Eigen's product, 512 (keeps the workspace small).
    const int kChunk = kernels::kHandKernels ? 64 : 512;
    for (int first = 0; first < states; first += kChunk) {
      const int count = std::min(kChunk, states - first);
      if (path_ == Path::bf16) {
        columns_.resize(count);
        columns_bf16_.resize(count);
        for (int j = 0; j < count; ++j) columns_[j] = store.column(first + j), columns_bf16_[j] = store.column_bf16(first + j);
        model.values_bf16(theta, columns_.data(), columns_bf16_.data(), count, out.middleCols(first, count),
                          gathered(store, first, count));
      } else if (gathered_) {
        columns_.resize(count);
        for (int j = 0; j < count; ++j) columns_[j] = store.column(first + j);
        model.values(theta, columns_.data(), count, out.middleCols(first, count), gathered(store, first, count));
      } else {
        model.values(theta, store.first(states).middleCols(first, count), out.middleCols(first, count));
      }
    }
  }

  // One SGD step on the minibatch of stored states states[0..b) with their actions and targets:
  // the minibatch's mean loss; theta and Adam's moments updated (grad: a workspace of theta's size).
  float sgd_step(DeltaModel<float>& model, float* theta, const FeatureStore& store, const int* states, int b,
                 const int* actions, const float* targets, float* grad, Adam& adam) {
    columns_.resize(b);
    for (int j = 0; j < b; ++j) columns_[j] = store.column(states[j]);  // old features: computed once
    const float* const* xb = nullptr;
    if (gathered_) {
      block_columns_.resize(b);
      for (int j = 0; j < b; ++j) block_columns_[j] = store.gathered_column(states[j]);
      xb = block_columns_.data();
    }
    if (path_ == Path::bf16) {
      columns_bf16_.resize(b);
      for (int j = 0; j < b; ++j) columns_bf16_[j] = store.column_bf16(states[j]);
      return model.train_step_bf16(theta, columns_.data(), columns_bf16_.data(), b, actions, targets, grad, adam, xb);
    }
    return model.train_step(theta, columns_.data(), b, actions, targets, grad, adam, xb);  // fused or reference
  }

 private:
  // The gathered block inputs of the stored states [first, first + count), or null.
  const float* const* gathered(const FeatureStore& store, int first, int count) {
    if (!gathered_) return nullptr;
    block_columns_.resize(count);
    for (int j = 0; j < count; ++j) block_columns_[j] = store.gathered_column(first + j);
    return block_columns_.data();
  }

  Path path_;
  bool gathered_ = false;                  // start_iteration gathered the block's inputs
  std::vector<const float*> columns_;     // a minibatch's columns (or a group of stored states')
  std::vector<const float*> block_columns_;  // the same states' gathered block inputs
  std::vector<const bf16*> columns_bf16_;  // the same, or a group of stored states' (values)
};

}  // namespace micarl
