// MicaRL's matrix kernels (src/micarl/micarl_kernels*.{hpp,cpp}) against double-precision references,
// on random shapes that include lengths and widths that are not multiples of the tiles (16-row
// packets, 64-row blocks, 1024-row chunks, 4 states, 6 columns), and the fused Adam step against
// the gradient followed by Adam::update, bit for bit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "optim/adam.hpp"
#include "micarl/cascade_q_network.hpp"
#include "micarl/delta_model.hpp"
#include "micarl/micarl_kernels.hpp"
#include "common/rng.hpp"

using namespace micarl;

namespace {

Eigen::MatrixXf random_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  Eigen::MatrixXf m(rows, cols);
  for (auto& v : m.reshaped()) v = static_cast<float>(rng.uniform(-1, 1));
  return m;
}

std::vector<const float*> column_pointers(const Eigen::MatrixXf& x) {
  std::vector<const float*> p(x.cols());
  for (Eigen::Index c = 0; c < x.cols(); ++c) p[c] = x.col(c).data();
  return p;
}

// Shapes: (length, states, columns).
struct Shape {
  int length, states, columns;
};
const Shape kShapes[] = {{1, 1, 1},     {15, 3, 5},     {16, 4, 6},     {17, 5, 7},      {63, 7, 13},
                         {64, 8, 12},   {65, 9, 11},    {100, 64, 52},  {1023, 6, 53},   {1024, 4, 6},
                         {1025, 13, 2}, {2100, 17, 23}, {3000, 64, 52}, {4960, 3, 50}};

}  // namespace

TEST_CASE("dot_products: out[b, j] = <x_b, w_j> within float rounding of the double product, any shape and stride") {
  Rng rng(101);
  for (const Shape& s : kShapes) {
    CAPTURE(s.length);
    CAPTURE(s.states);
    CAPTURE(s.columns);
    const Eigen::MatrixXf x = random_matrix(s.length, s.states, rng), w = random_matrix(s.length, s.columns, rng);
    const auto px = column_pointers(x);
    const Eigen::MatrixXd exact = x.cast<double>().transpose() * w.cast<double>();
    const Eigen::MatrixXd scale = x.cast<double>().cwiseAbs().transpose() * w.cast<double>().cwiseAbs();
    // Both output layouts the package uses: states contiguous (training) and columns contiguous
    // (the features of a round, written as rows of the store), with a stride wider than the block.
    Eigen::MatrixXf by_state(s.states + 3, s.columns), by_column(s.columns + 2, s.states);
    kernels::dot_products<float>(s.length, s.states, px.data(), s.columns, w.data(), s.length, by_state.data(), 1,
                                 by_state.outerStride(), true);
    kernels::dot_products<float>(s.length, s.states, px.data(), s.columns, w.data(), s.length, by_column.data(),
                                 by_column.outerStride(), 1, false);
    double worst = 0;
    for (int b = 0; b < s.states; ++b)
      for (int j = 0; j < s.columns; ++j) {
        worst = std::max(worst, std::abs(by_state(b, j) - exact(b, j)) / scale(b, j));
        CHECK(by_state(b, j) == by_column(j, b));  // the layout does not change the arithmetic
      }
    CHECK(worst < 1e-6 * std::sqrt(double(s.length)) + 1e-7);
  }
}

TEST_CASE("dot_products: one to three columns (a fan-in's delta head) give, bit for bit, the sums of a wider product") {
  // Each sum must not depend on the columns computed beside it (the AVX-512 kernels take up to
  // three in their own tiles, with more states per tile): against the first columns of five.
  Rng rng(105);
  for (const int length : {15, 33, 1023, 1500, 4961})
    for (const int states : {1, 5, 6, 7, 9, 13, 64}) {
      CAPTURE(length);
      CAPTURE(states);
      const Eigen::MatrixXf x = random_matrix(length, states, rng), w = random_matrix(length, 5, rng);
      const auto px = column_pointers(x);
      Eigen::MatrixXf wide(states, 5);
      kernels::dot_products<float>(length, states, px.data(), 5, w.data(), length, wide.data(), 1, states, true);
      for (const int columns : {1, 2, 3})
        for (const bool prefetch : {true, false}) {
          Eigen::MatrixXf narrow = Eigen::MatrixXf::Constant(states, columns, -7);
          kernels::dot_products<float>(length, states, px.data(), columns, w.data(), length, narrow.data(), 1, states,
                                       prefetch);
          CHECK((narrow.array() == wide.leftCols(columns).array()).all());
        }
    }
}

TEST_CASE("outer_products: out[:, j] = sum_b g[b, j] x_b within float rounding of the double product") {
  Rng rng(102);
  for (const Shape& s : kShapes) {
    CAPTURE(s.length);
    CAPTURE(s.states);
    CAPTURE(s.columns);
    const Eigen::MatrixXf x = random_matrix(s.length, s.states, rng), g = random_matrix(s.states, s.columns, rng);
    const auto px = column_pointers(x);
    const Eigen::MatrixXd exact = x.cast<double>() * g.cast<double>();
    const Eigen::MatrixXd scale = x.cast<double>().cwiseAbs() * g.cast<double>().cwiseAbs();
    Eigen::MatrixXf out(s.length + 5, s.columns);
    out.setConstant(7);
    kernels::outer_products<float>(s.length, s.states, px.data(), s.columns, g.data(), s.states, out.data(),
                                   out.outerStride());
    const double worst = ((out.topRows(s.length).cast<double>() - exact).cwiseAbs().array() / scale.array()).maxCoeff();
    CHECK(worst < 1e-6 * std::sqrt(double(s.states)) + 1e-7);
    CHECK((out.bottomRows(5).array() == 7).all());  // nothing written past the rows
  }
}

TEST_CASE("outer_products_adam is the gradient then Adam's step, bit for bit, over several steps") {
  Rng rng(103);
  for (const Shape& s : kShapes) {
    CAPTURE(s.length);
    CAPTURE(s.states);
    CAPTURE(s.columns);
    const Eigen::Index size = Eigen::Index(s.length) * s.columns;
    const Eigen::MatrixXf x = random_matrix(s.length, s.states, rng);
    const auto px = column_pointers(x);
    Eigen::VectorXf p_fused = random_matrix(size, 1, rng), p_plain = p_fused, grad(size);
    Adam fused(size), plain(size);
    for (int step = 0; step < 3; ++step) {
      const Eigen::MatrixXf g = random_matrix(s.states, s.columns, rng) * 1e-2f;
      const AdamStep c = fused.begin_step();
#ifdef MICARL_AVX512_KERNELS
      kernels::outer_products_adam(s.length, s.states, px.data(), s.columns, g.data(), s.states, c, p_fused.data(),
                                   fused.first_moment_data(), fused.second_moment_data(), s.length);
#else
      kernels::outer_products<float>(s.length, s.states, px.data(), s.columns, g.data(), s.states, grad.data(), s.length);
      fused.update(c, p_fused.data(), grad.data(), 0, size);
#endif
      kernels::outer_products<float>(s.length, s.states, px.data(), s.columns, g.data(), s.states, grad.data(), s.length);
      plain.step(p_plain, grad);
    }
    CHECK((p_fused.array() == p_plain.array()).all());
    CHECK(p_fused.allFinite());
  }
}

#ifdef MICARL_AVX512_KERNELS
TEST_CASE("unit_products: a fan-in block's two row ranges against its units, within float rounding of the double product") {
  // (head, first, recent, states, units): inputs only, both ranges, more than 64 units, one unit.
  struct UnitShape { int head, first, recent, states, units; };
  Rng rng(97);
  for (const UnitShape u : {UnitShape{6, 6, 0, 5, 50}, UnitShape{6, 106, 50, 16, 50}, UnitShape{4, 14, 10, 7, 10},
                            UnitShape{3, 40, 37, 9, 70}, UnitShape{2, 2, 1, 1, 1}, UnitShape{5, 9, 200, 64, 16}})
    for (const bool contiguous : {true, false}) {
      CAPTURE(u.units);
      CAPTURE(contiguous);
      const int d = u.head + u.recent, length = u.first + u.recent;
      const Eigen::MatrixXf x = random_matrix(length, u.states, rng), w = random_matrix(u.units, d, rng);
      const Eigen::Index ldw = (u.units + 15) / 16 * 16;
      Eigen::MatrixXf wr = Eigen::MatrixXf::Zero(ldw, d);  // row after row: column r holds row r's units
      wr.topRows(u.units) = w;
      const auto px = column_pointers(x);
      // out[b*sb + j*sj]: units contiguous per state, or states contiguous per unit.
      const Eigen::Index sb = contiguous ? u.units : 1, sj = contiguous ? 1 : u.states;
      std::vector<float> out(static_cast<std::size_t>(u.units) * u.states, -7.0f);
      kernels::unit_products(u.head, u.first, u.recent, u.states, px.data(), u.units, wr.data(), ldw, out.data(), sb, sj);
      Eigen::MatrixXd rows(d, u.states);
      rows.topRows(u.head) = x.topRows(u.head).cast<double>();
      rows.bottomRows(u.recent) = x.middleRows(u.first, u.recent).cast<double>();
      const Eigen::MatrixXd expected = w.cast<double>() * rows;  // (units x states)
      double worst = 0;
      for (int b = 0; b < u.states; ++b)
        for (int j = 0; j < u.units; ++j) worst = std::max(worst, std::abs(out[b * sb + j * sj] - expected(j, b)));
      CHECK(worst < 1e-5 * d);
      // Each sum is taken in row order: the first unit of the first state, summed here the same way.
      float sequential = 0;
      for (int r = 0; r < d; ++r) sequential = std::fma(x(r < u.head ? r : u.first + r - u.head, 0), w(0, r), sequential);
      CHECK(out[0] == sequential);

      // With a bias, act(sum + bias): the float add, then Eigen's packet functions on every value
      // (an aligned array of whole packets takes them for all its elements).
      const Eigen::VectorXf bias = random_matrix(u.units, 1, rng);
      const int padded = (u.units * u.states + 15) / 16 * 16;
      Eigen::ArrayXf pre = Eigen::ArrayXf::Zero(padded);
      for (int b = 0; b < u.states; ++b)
        for (int j = 0; j < u.units; ++j) pre[b * u.units + j] = out[b * sb + j * sj] + bias[j];
      for (const auto activation : {kernels::UnitActivation::tanh, kernels::UnitActivation::relu}) {
        std::vector<float> act(out.size(), -7.0f);
        kernels::unit_products(u.head, u.first, u.recent, u.states, px.data(), u.units, wr.data(), ldw, act.data(), sb,
                               sj, bias.data(), activation);
        const Eigen::ArrayXf expected_act =
            activation == kernels::UnitActivation::tanh ? Eigen::ArrayXf(pre.tanh()) : Eigen::ArrayXf(pre.max(0.0f));
        bool same = true;
        double off = 0;
        for (int b = 0; b < u.states; ++b)
          for (int j = 0; j < u.units; ++j) {
            const float v = act[b * sb + j * sj];
            same = same && v == expected_act[b * u.units + j];
            const double formula = activation == kernels::UnitActivation::tanh ? std::tanh(double(pre[b * u.units + j]))
                                                                              : std::max(0.0, double(pre[b * u.units + j]));
            off = std::max(off, std::abs(v - formula));
          }
        CHECK(same);
        CHECK(off < 1e-6);
      }
    }
}
#endif

#ifdef MICARL_AVX512_KERNELS
TEST_CASE("unit_outer_products: a fan-in block's weight gradient is outer_products' on each range, bit for bit") {
  struct UnitShape { int head, first, recent, states, units; };
  Rng rng(98);
  for (const UnitShape u : {UnitShape{6, 6, 0, 5, 50}, UnitShape{6, 106, 50, 64, 50}, UnitShape{4, 14, 10, 7, 10},
                            UnitShape{3, 40, 37, 9, 70}, UnitShape{2, 2, 1, 1, 1}, UnitShape{5, 9, 200, 64, 16}}) {
    CAPTURE(u.units);
    CAPTURE(u.recent);
    const int d = u.head + u.recent, length = u.first + u.recent;
    const Eigen::MatrixXf x = random_matrix(length, u.states, rng), g = random_matrix(u.states, u.units, rng);
    const auto px = column_pointers(x);
    const Eigen::Index ldg = (u.units + 15) / 16 * 16;
    Eigen::MatrixXf gt = Eigen::MatrixXf::Zero(ldg, u.states);  // state after state
    gt.topRows(u.units) = g.transpose();
    const Eigen::Index ldo = d + 3;
    Eigen::MatrixXf out = Eigen::MatrixXf::Constant(ldo, u.units, 7), expected = out;
    kernels::unit_outer_products(u.head, u.first, u.recent, u.states, px.data(), u.units, gt.data(), ldg, out.data(), ldo);
    // The reference: outer_products on the input rows, then on the recent rows read at their offset.
    kernels::outer_products<float>(u.head, u.states, px.data(), u.units, g.data(), u.states, expected.data(), ldo);
    std::vector<const float*> shifted(px);
    for (auto& p : shifted) p += u.first;
    if (u.recent > 0)
      kernels::outer_products<float>(u.recent, u.states, shifted.data(), u.units, g.data(), u.states,
                                     expected.data() + u.head, ldo);
    CHECK((out.array() == expected.array()).all());  // the padding rows [d, ldo) untouched in both
    float sequential = 0;  // the first weight's sum over the states, in order
    for (int b = 0; b < u.states; ++b) sequential = std::fma(x(0, b), g(b, 0), sequential);
    CHECK(out(0, 0) == sequential);
    const Eigen::MatrixXd exact = x.cast<double>().topRows(u.head) * g.cast<double>();
    CHECK((out.topRows(u.head).cast<double>() - exact).cwiseAbs().maxCoeff() < 1e-5 * u.states);
  }
}
#endif

TEST_CASE("DeltaModel::train_step equals loss_and_gradient then Adam::step, bit for bit") {
  Rng rng(104);
  // The full cascade's block, and a fan-in block (--fan-in: two input ranges, tests/test_fan_in.cpp).
  for (const BlockInputs inputs : {BlockInputs::all(96), BlockInputs{6, 40, 33}})
  for (int n : {3, 10, 50}) {
    CAPTURE(n);
    CAPTURE(inputs.size());
    const int d = 96, actions = 3, batch = 24;
    DeltaModel<float> model(d, n, actions, Activation::tanh, inputs);
    Eigen::VectorXf theta = random_matrix(model.parameter_count(), 1, rng) * 0.1f, theta_plain = theta;
    Eigen::VectorXf grad(theta.size()), grad_plain(theta.size());
    const Eigen::MatrixXf x = random_matrix(d, batch, rng);
    const auto px = column_pointers(x);
    std::vector<int> a(batch);
    Eigen::VectorXf t(batch);
    for (int j = 0; j < batch; ++j) a[j] = rng.uniform_int(actions), t[j] = static_cast<float>(rng.uniform(-1, 1));
    // A fan-in block's inputs gathered (FeatureStore::gather_rows: what the iteration passes),
    // read there instead of in place: the same sums.
    Eigen::MatrixXf gathered(inputs.size(), batch);
    gathered.topRows(inputs.head) = x.topRows(inputs.head);
    gathered.bottomRows(inputs.recent) = x.middleRows(inputs.recent_first, inputs.recent);
    const auto pg = column_pointers(gathered);
    const float* const* xb = inputs.size() < d ? pg.data() : nullptr;
    Eigen::VectorXf theta_gathered = theta;
    Adam adam(theta.size()), adam_plain(theta.size()), adam_gathered(theta.size());
    for (int step = 0; step < 3; ++step) {
      const float loss = model.train_step(theta.data(), px.data(), batch, a.data(), t.data(), grad.data(), adam);
      const float loss_plain =
          model.loss_and_gradient(theta_plain.data(), px.data(), batch, a.data(), t.data(), grad_plain.data());
      adam_plain.step(theta_plain, grad_plain);
      CHECK(loss == loss_plain);
      CHECK(model.train_step(theta_gathered.data(), px.data(), batch, a.data(), t.data(), grad.data(), adam_gathered, xb) == loss);
    }
    CHECK((theta.array() == theta_plain.array()).all());
    CHECK((theta_gathered.array() == theta.array()).all());
    if (xb) {  // and the values
      Eigen::MatrixXf in_place(actions, batch), from_gathered(actions, batch);
      model.values(theta.data(), px.data(), batch, in_place);
      model.values(theta.data(), px.data(), batch, from_gathered, xb);
      CHECK((in_place.array() == from_gathered.array()).all());
    }
  }
}

TEST_CASE("a state's features do not depend on the other states of its batch (one pass for K copies = K passes for one)") {
  CascadeQNetwork net(6, 3, 50, Activation::tanh);
  Rng rng(105);
  for (int k = 0; k < 12; ++k) {
    const int d = net.feature_size();
    net.add_block(random_matrix(d, 50, rng) * (1 / std::sqrt(float(d))), random_matrix(50, 1, rng) * 0.1f);
  }
  const Eigen::MatrixXf states = random_matrix(6, 16, rng);
  Eigen::MatrixXf together(net.feature_size(), 16);
  net.features(states, together);
  // The double-precision cascade, with std::tanh (Eigen's float tanh differs from it by ~1e-7).
  Eigen::MatrixXd exact(net.feature_size(), 16);
  exact.topRows(6) = states.cast<double>();
  for (int k = 0; k < net.blocks(); ++k) {
    const int d = net.block_input_size(k);
    exact.middleRows(d, 50) = ((net.block_weights_t(k).cast<double>().transpose() * exact.topRows(d)).colwise() +
                               net.block_bias(k).cast<double>()).array().tanh().matrix();
  }
  CHECK((together.cast<double>() - exact).cwiseAbs().maxCoeff() < 1e-5);
  for (int j = 0; j < 16; ++j) {
    Eigen::MatrixXf alone(net.feature_size(), 1);
    net.features(states.col(j), alone);
    if constexpr (kernels::kHandKernels)
      CHECK((alone.col(0).array() == together.col(j).array()).all());
    else
      CHECK((alone.col(0) - together.col(j)).cwiseAbs().maxCoeff() < 1e-5f);
  }
}
