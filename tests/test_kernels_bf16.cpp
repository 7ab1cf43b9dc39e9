// --precision bf16: the conversion, the bf16 kernels against double references of the rounded
// inputs, the fused Adam step against its parts bit for bit, and bf16 training against float.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "optim/adam.hpp"
#include "micarl/bf16.hpp"
#include "micarl/delta_model.hpp"
#include "micarl/micarl.hpp"
#include "micarl/micarl_kernels.hpp"
#include "common/rng.hpp"

using namespace micarl;

namespace {

// A column-major matrix of bf16 values (rows padded with zeros to `stride`) and its float value.
struct Bf16Matrix {
  Eigen::Index rows, cols, stride;
  std::vector<bf16> data;
  Eigen::MatrixXd exact;  // the rounded values, in double
  Bf16Matrix(Eigen::Index r, Eigen::Index c, Rng& rng) : rows(r), cols(c), stride((r + 31) / 32 * 32) {
    data.assign(static_cast<std::size_t>(stride * c), 0);
    exact.resize(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) {
        const bf16 h = to_bf16(static_cast<float>(rng.uniform(-1, 1)));
        data[j * stride + i] = h;
        exact(i, j) = from_bf16(h);
      }
  }
  const bf16* col(Eigen::Index j) const { return data.data() + j * stride; }
  std::vector<const bf16*> pointers() const {
    std::vector<const bf16*> p(cols);
    for (Eigen::Index j = 0; j < cols; ++j) p[j] = col(j);
    return p;
  }
};

struct Shape {
  int length, states, columns;
};

}  // namespace

TEST_CASE("to_bf16 rounds to nearest even, as the vector instruction does, on every kind of float") {
  CHECK(to_bf16(1.0f) == 0x3f80);
  CHECK(from_bf16(to_bf16(1.0f + 1.0f / 256)) == 1.0f);           // a tie: to the even 1.0
  CHECK(from_bf16(to_bf16(1.0f + 3.0f / 256)) == 1.0f + 1.0f / 64);  // a tie: to the even 1 + 2^-6
  CHECK(from_bf16(to_bf16(-2.5f)) == -2.5f);
  std::vector<float> values = {0.0f, -0.0f, 1e-40f, -1e-40f, std::numeric_limits<float>::min(),
                               std::numeric_limits<float>::max(), std::numeric_limits<float>::infinity(),
                               -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
  Rng rng(201);
  for (int k = 0; k < 5000; ++k) values.push_back(static_cast<float>(rng.uniform(-1, 1) * std::pow(10.0, rng.uniform(-30, 30))));
  std::vector<bf16> vector_result(values.size());
  to_bf16(values.data(), vector_result.data(), static_cast<Eigen::Index>(values.size()));
  int differ = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (std::isnan(values[k])) {
      CHECK(std::isnan(from_bf16(vector_result[k])));
      CHECK(std::isnan(from_bf16(to_bf16(values[k]))));
      continue;
    }
    differ += vector_result[k] != to_bf16(values[k]);
    // Within half a unit in the last place of bf16 (2^-8 relative), or flushed denormals.
    if (std::abs(values[k]) >= std::numeric_limits<float>::min() && std::isfinite(values[k]) &&
        std::abs(values[k]) < 1e38f)
      CHECK(std::abs(from_bf16(to_bf16(values[k])) - values[k]) <= std::abs(values[k]) * (1.0f / 256));
  }
  CHECK(differ == 0);
}

#ifdef MICARL_BF16_KERNELS

TEST_CASE("dot_products_bf16: float sums of the bf16 inputs, any shape") {
  Rng rng(202);
  for (const Shape& s : {Shape{1, 1, 1}, Shape{31, 3, 5}, Shape{32, 4, 6}, Shape{33, 5, 7}, Shape{100, 64, 52},
                         Shape{2047, 6, 53}, Shape{2048, 4, 6}, Shape{2049, 13, 2}, Shape{4960, 9, 50}}) {
    CAPTURE(s.length);
    CAPTURE(s.states);
    CAPTURE(s.columns);
    const Bf16Matrix x(s.length, s.states, rng), w(s.length, s.columns, rng);
    const auto px = x.pointers();
    Eigen::MatrixXf out(s.states, s.columns);
    kernels::dot_products_bf16(s.length, s.states, px.data(), s.columns, w.data.data(), w.stride, out.data(), 1,
                               s.states);
    const Eigen::MatrixXd exact = x.exact.transpose() * w.exact;
    const Eigen::MatrixXd scale = x.exact.cwiseAbs().transpose() * w.exact.cwiseAbs();
    const double worst = ((out.cast<double>() - exact).cwiseAbs().array() / scale.array()).maxCoeff();
    CHECK(worst < 1e-6 * std::sqrt(double(s.length)) + 1e-7);
  }
}

TEST_CASE("dot_products_bf16: one to three columns (a fan-in's delta head) give, bit for bit, the sums of a wider product") {
  Rng rng(206);
  for (const int length : {31, 33, 2047, 3000, 4961})
    for (const int states : {1, 5, 6, 7, 9, 13, 64}) {
      CAPTURE(length);
      CAPTURE(states);
      const Bf16Matrix x(length, states, rng), w(length, 5, rng);
      const auto px = x.pointers();
      Eigen::MatrixXf wide(states, 5);
      kernels::dot_products_bf16(length, states, px.data(), 5, w.data.data(), w.stride, wide.data(), 1, states);
      for (const int columns : {1, 2, 3}) {
        Eigen::MatrixXf narrow = Eigen::MatrixXf::Constant(states, columns, -7);
        kernels::dot_products_bf16(length, states, px.data(), columns, w.data.data(), w.stride, narrow.data(), 1, states);
        CHECK((narrow.array() == wide.leftCols(columns).array()).all());
      }
    }
}

TEST_CASE("outer_products_bf16: float sums over the states (odd counts too) of bf16 inputs") {
  Rng rng(203);
  for (const Shape& s : {Shape{16, 1, 1}, Shape{32, 3, 5}, Shape{48, 4, 6}, Shape{64, 5, 7}, Shape{80, 64, 52},
                         Shape{1008, 7, 13}, Shape{4960, 64, 53}}) {
    CAPTURE(s.length);
    CAPTURE(s.states);
    CAPTURE(s.columns);
    const Bf16Matrix x(s.length, s.states, rng);
    const auto px = x.pointers();
    Eigen::MatrixXf g(s.states, s.columns);
    for (auto& v : g.reshaped()) v = static_cast<float>(rng.uniform(-1, 1));
    Eigen::MatrixXd g_rounded(s.states, s.columns);
    for (Eigen::Index k = 0; k < g.size(); ++k) g_rounded.data()[k] = from_bf16(to_bf16(g.data()[k]));
    Eigen::MatrixXf out(s.length + 16, s.columns);
    out.setConstant(7);
    kernels::outer_products_bf16(s.length, s.states, px.data(), s.columns, g.data(), s.states, out.data(),
                                 out.outerStride());
    const Eigen::MatrixXd exact = x.exact * g_rounded, scale = x.exact.cwiseAbs() * g_rounded.cwiseAbs();
    const double worst = ((out.topRows(s.length).cast<double>() - exact).cwiseAbs().array() / scale.array()).maxCoeff();
    CHECK(worst < 1e-6 * std::sqrt(double(s.states)) + 1e-7);
    CHECK((out.bottomRows(16).array() == 7).all());
  }
}

TEST_CASE("outer_products_adam_bf16 is the bf16 gradient, Adam's step and the rounded copy, bit for bit") {
  Rng rng(204);
  for (const Shape& s : {Shape{32, 3, 5}, Shape{80, 64, 52}, Shape{1008, 7, 13}}) {
    CAPTURE(s.length);
    const Bf16Matrix x(s.length, s.states, rng);
    const auto px = x.pointers();
    const Eigen::Index size = Eigen::Index(s.length) * s.columns, stride16 = (s.length + 31) / 32 * 32;
    Eigen::VectorXf p(size), q(size), grad(size);
    for (auto& v : p) v = static_cast<float>(rng.uniform(-1, 1));
    q = p;
    std::vector<bf16> p16(static_cast<std::size_t>(stride16 * s.columns), 0);
    Adam fused(size), plain(size);
    for (int step = 0; step < 3; ++step) {
      Eigen::MatrixXf g(s.states, s.columns);
      for (auto& v : g.reshaped()) v = static_cast<float>(rng.uniform(-1e-2, 1e-2));
      const AdamStep c = fused.begin_step();
      kernels::outer_products_adam_bf16(s.length, s.states, px.data(), s.columns, g.data(), s.states, c, p.data(),
                                        fused.first_moment_data(), fused.second_moment_data(), s.length, p16.data(), stride16);
      kernels::outer_products_bf16(s.length, s.states, px.data(), s.columns, g.data(), s.states, grad.data(), s.length);
      plain.step(q, grad);
    }
    CHECK((p.array() == q.array()).all());
    for (int j = 0; j < s.columns; ++j)
      for (int r = 0; r < s.length; ++r) CHECK(p16[j * stride16 + r] == to_bf16(q[j * s.length + r]));
  }
}

TEST_CASE("bf16 training follows float training: a CartPole run learns, losses within bf16's precision") {
  MicaRLSettings s;  // the paper's settings, 12 iterations, as the float test
  s.bf16 = true;
  MicaRL agent("CartPole-v1", s, 1);
  MicaRLSettings f;
  MicaRL reference("CartPole-v1", f, 1);
  double last = 0;
  for (int i = 0; i < 12; ++i) last = agent.iterate().reward;
  CHECK(last > 200);
  // One iteration from the same start: the first epoch's targets are the same (delta^0 = 0), so
  // the first losses differ only by the rounding of the products' inputs.
  MicaRL a("CartPole-v1", s, 7), b("CartPole-v1", f, 7);
  const IterationResult ra = a.iterate(), rb = b.iterate();
  CHECK(ra.steps == rb.steps);
  CHECK(ra.reward == rb.reward);  // pi_1 is uniform in both: the same episodes
  CHECK(std::abs(ra.loss - rb.loss) < 0.05 * rb.loss);
  CHECK(std::abs(ra.entropy - rb.entropy) < 0.05);
}

TEST_CASE("bf16 with a fan-in: the delta head's products on the rounded store and W_do, the block's in float, against a double reference") {
  // A fan-in block (inputs [0, 5), recent units [20, 32)) over d = 48 stored rows, the bf16
  // columns padded to 64: values_bf16 and one train_step_bf16 against the explicit formulas with
  // only the head's inputs rounded; the controls show that the tolerance tells both roundings apart.
  const int d = 48, n = 4, actions = 3, batch = 7;
  const BlockInputs in{5, 20, 12};
  DeltaModel<float> model(d, n, actions, Activation::tanh, in);
  DeltaModel<double> layout(d, n, actions, Activation::tanh, in);  // the same views, on doubles
  REQUIRE(model.rows_bf16() == 64);
  Rng rng(311);
  Eigen::VectorXf theta(model.parameter_count());
  for (auto& v : theta) v = static_cast<float>(rng.uniform(-0.5, 0.5));
  Eigen::MatrixXf x(d, batch);
  for (auto& v : x.reshaped()) v = static_cast<float>(rng.uniform(-1, 1));
  std::vector<bf16> xh(static_cast<std::size_t>(model.rows_bf16()) * batch, bf16(0));
  std::vector<const float*> px(batch);
  std::vector<const bf16*> pxh(batch);
  Eigen::MatrixXd xr(d, batch);  // the rounded columns, exactly
  for (int j = 0; j < batch; ++j) {
    to_bf16(x.col(j).data(), xh.data() + j * model.rows_bf16(), d);
    px[j] = x.col(j).data(), pxh[j] = xh.data() + j * model.rows_bf16();
    for (int r = 0; r < d; ++r) xr(r, j) = from_bf16(pxh[j][r]);
  }
  std::vector<int> rows;
  for (int r = 0; r < in.head; ++r) rows.push_back(r);
  for (int r = 0; r < in.recent; ++r) rows.push_back(in.recent_first + r);
  const auto rounded = [](const Eigen::MatrixXd& w) {
    Eigen::MatrixXd out = w;
    for (auto& v : out.reshaped()) v = from_bf16(to_bf16(static_cast<float>(v)));
    return out;
  };
  // delta = W_do^T x_head + W_dn act(W_b^T x_block + b_b) + b_d, from theta in double.
  struct Forward { Eigen::MatrixXd h, delta; };
  const auto forward = [&](const Eigen::VectorXd& t, const Eigen::MatrixXd& x_block, const Eigen::MatrixXd& x_head, bool round_w) {
    const Eigen::MatrixXd wb = layout.block_weights_t(t.data()), wdo = layout.delta_old_t(t.data());
    Forward f;
    f.h = ((wb.transpose() * x_block(rows, Eigen::all)).colwise() + Eigen::VectorXd(layout.block_bias(t.data()))).array().tanh();
    f.delta = ((round_w ? rounded(wdo) : wdo).transpose() * x_head + Eigen::MatrixXd(layout.delta_new(t.data())) * f.h).colwise() +
              Eigen::VectorXd(layout.delta_bias(t.data()));
    return f;
  };
  const Eigen::VectorXd t0 = theta.cast<double>();
  const Eigen::MatrixXd xd = x.cast<double>();
  const Forward expected = forward(t0, xd, xr, true);

  model.round_weights(theta.data());
  Eigen::MatrixXf out(actions, batch);
  model.values_bf16(theta.data(), px.data(), pxh.data(), batch, out);
  const double tolerance = 1e-5;
  CHECK((out.cast<double>() - expected.delta).cwiseAbs().maxCoeff() < tolerance);
  CHECK((forward(t0, xd, xd, false).delta - expected.delta).cwiseAbs().maxCoeff() > 10 * tolerance);  // the head's rounding shows
  CHECK((forward(t0, xr, xr, true).delta - expected.delta).cwiseAbs().maxCoeff() > 10 * tolerance);   // so would the block's

  // One step: the loss, and the gradient as Adam's first moment keeps it ((1 - beta1) g from zero).
  std::vector<int> a(batch);
  std::vector<float> targets(batch);
  for (int j = 0; j < batch; ++j) a[j] = rng.uniform_int(actions), targets[j] = static_cast<float>(rng.uniform(-2, 2));
  Eigen::MatrixXd gd = Eigen::MatrixXd::Zero(batch, actions);  // dL/ddelta, states on rows
  double loss = 0;
  for (int j = 0; j < batch; ++j) {
    const double r = expected.delta(a[j], j) - targets[j];
    loss += r * r / batch;
    gd(j, a[j]) = 2 * r / batch;
  }
  const Eigen::MatrixXd gu = ((gd * Eigen::MatrixXd(layout.delta_new(t0.data()))).array() *
                              (1 - expected.h.transpose().array().square())).matrix();  // dL/du (batch x n)
  Eigen::VectorXd g(t0.size());
  layout.block_weights_t(g.data()) = xd(rows, Eigen::all) * gu;
  layout.delta_old_t(g.data()) = xr * rounded(gd);  // the kernel's pairs round the residuals too
  layout.block_bias(g.data()) = gu.colwise().sum().transpose();
  layout.delta_new(g.data()) = gd.transpose() * expected.h.transpose();
  layout.delta_bias(g.data()) = gd.colwise().sum().transpose();
  Adam adam(theta.size());
  Eigen::VectorXf grad(theta.size());
  Eigen::VectorXf stepped = theta;
  const float step_loss = model.train_step_bf16(stepped.data(), px.data(), pxh.data(), batch, a.data(), targets.data(),
                                                grad.data(), adam);
  CHECK(std::abs(step_loss - loss) < tolerance * (1 + loss));
  const Eigen::Map<const Eigen::VectorXf> m(adam.first_moment_data(), theta.size());
  CHECK((m.cast<double>() / 0.1 - g).cwiseAbs().maxCoeff() < tolerance * (1 + g.cwiseAbs().maxCoeff()));
  CHECK(layout.delta_old_t(g.data()).cwiseAbs().maxCoeff() > 1e-3);
  CHECK(layout.block_weights_t(g.data()).cwiseAbs().maxCoeff() > 1e-3);
  // The rounded W_do followed the step: the values at the new theta are the formula's again.
  CHECK((stepped.array() != theta.array()).any());
  model.values_bf16(stepped.data(), px.data(), pxh.data(), batch, out);
  CHECK((out.cast<double>() - forward(stepped.cast<double>(), xd, xr, true).delta).cwiseAbs().maxCoeff() < tolerance);

  // The block's inputs gathered (FeatureStore::gather_rows), as the iteration passes them: the
  // same step and the same values, bit for bit.
  Eigen::MatrixXf gathered = xd(rows, Eigen::all).cast<float>();
  std::vector<const float*> pg(batch);
  for (int j = 0; j < batch; ++j) pg[j] = gathered.col(j).data();
  model.round_weights(theta.data());
  Adam adam_gathered(theta.size());
  Eigen::VectorXf stepped_gathered = theta;
  CHECK(model.train_step_bf16(stepped_gathered.data(), px.data(), pxh.data(), batch, a.data(), targets.data(),
                              grad.data(), adam_gathered, pg.data()) == step_loss);
  CHECK((stepped_gathered.array() == stepped.array()).all());
  Eigen::MatrixXf out_gathered(actions, batch);
  model.values_bf16(stepped.data(), px.data(), pxh.data(), batch, out_gathered, pg.data());
  CHECK((out_gathered.array() == out.array()).all());
}

TEST_CASE("bf16 with a fan-in: an iteration learns as fp32's does, and a fan-in of every unit is the full cascade's bf16, bit for bit") {
  MicaRLSettings s;  // CartPole's paper setting, a fan-in of one block
  s.bf16 = true;
  s.fan_in = s.block_size;
  MicaRLSettings f = s;
  f.bf16 = false;
  MicaRL a("CartPole-v1", s, 7), b("CartPole-v1", f, 7);
  for (int i = 0; i < 3; ++i) {
    const IterationResult ra = a.iterate(), rb = b.iterate();
    CAPTURE(i);
    CHECK(ra.steps == rb.steps);
    if (i == 0) CHECK(ra.reward == rb.reward);  // pi_1 is uniform in both: the same episodes
    CHECK(std::abs(ra.loss - rb.loss) < 0.05 * rb.loss);
    if (i == 0) CHECK(ra.loss != rb.loss);  // the products are bf16's
  }
  MicaRLSettings all = s;
  all.fan_in = 100 * s.block_size;
  MicaRLSettings full = s;
  full.fan_in = CascadeQNetwork::kAllUnits;
  MicaRL c("CartPole-v1", all, 3), e("CartPole-v1", full, 3);
  for (int i = 0; i < 3; ++i) {
    const IterationResult rc = c.iterate(), re = e.iterate();
    CHECK(rc.loss == re.loss);
    CHECK(rc.entropy == re.entropy);
    CHECK(rc.reward == re.reward);
  }
}

#endif  // MICARL_BF16_KERNELS
