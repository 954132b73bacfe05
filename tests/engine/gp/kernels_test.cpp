// Every copy of the Kriging kernels that this CPU runs gives the same bits, for predictions and
// for the likelihood with its gradient (engine/gp/kernels.hpp).
#include "engine/gp/kernels.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/gp/expected_improvement.hpp"
#include "engine/io/rng.hpp"

using namespace egompc::engine;

namespace {
std::vector<const kernels::Table*> available() {
  std::vector<const kernels::Table*> out;
  for (const char* name : {"baseline", "x86-64-v3", "x86-64-v4"})
    if (const kernels::Table* t = kernels::by_name(name)) out.push_back(t);
  return out;
}
}  // namespace

TEST(Kernels, TheBaselineCopyAlwaysExistsAndTheActiveOneIsAvailable) {
  ASSERT_NE(kernels::by_name("baseline"), nullptr);
  EXPECT_EQ(kernels::by_name("no-such-copy"), nullptr);
  EXPECT_EQ(kernels::by_name(kernels::active().name), &kernels::active());
}

TEST(Kernels, EveryCopyGivesTheSamePredictionBits) {
  const long n = 37, d = 5, qp = 48;
  Rng rng(11);
  Eigen::MatrixXd zq(qp, d), Z(n, d), L = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd alpha(n), u(n);
  for (long i = 0; i < zq.size(); ++i) zq.data()[i] = rng.uniform(-2, 2);
  for (long i = 0; i < Z.size(); ++i) Z.data()[i] = rng.uniform(-2, 2);
  for (long j = 0; j < n; ++j) {
    alpha[j] = rng.uniform(-1, 1);
    u[j] = rng.uniform(-1, 1);
    for (long i = j; i < n; ++i) L(i, j) = rng.uniform(-1, 1);
    L(j, j) = 2.0 + rng.uniform(0, 1);  // well conditioned
  }
  const auto Lt = L.triangularView<Eigen::Lower>();
  std::vector<double> scratch(kernels::kFormsScratchPerPoint * n);
  const auto copies = available();
  for (bool se : {true, false}) {
    Eigen::MatrixXd C0(qp, n), C(qp, n);
    Eigen::VectorXd w0(qp), s0(qp), t0(qp), w(qp), s(qp), t(qp);
    copies[0]->cross(zq.data(), qp, d, Z.data(), n, se, C0.data());
    copies[0]->forms(C0.data(), qp, qp, alpha.data(), L.data(), n, u.data(), scratch.data(), w0.data(), s0.data(),
                     t0.data());
    // The baseline agrees with a plain evaluation of the formulas.
    const double q = (zq.row(3) - Z.row(5)).squaredNorm();
    const double r = std::sqrt(5.0 * q);
    EXPECT_NEAR(C0(3, 5), se ? std::exp(-0.5 * q) : (1 + r + r * r / 3) * std::exp(-r), 1e-15);
    EXPECT_NEAR(w0[7], alpha.dot(C0.row(7)), 1e-12);
    for (int row : {0, 7, 40}) {  // in a group of three chunks, and in a single chunk
      const Eigen::VectorXd a = Lt.solve(C0.row(row).transpose());
      EXPECT_NEAR(s0[row], a.squaredNorm(), 1e-12 * (1 + a.squaredNorm()));
      EXPECT_NEAR(t0[row], u.dot(a), 1e-12 * (1 + a.norm()));
    }
    for (const auto* k : copies) {
      k->cross(zq.data(), qp, d, Z.data(), n, se, C.data());
      k->forms(C.data(), qp, qp, alpha.data(), L.data(), n, u.data(), scratch.data(), w.data(), s.data(), t.data());
      EXPECT_TRUE((C.array() == C0.array()).all()) << k->name;
      EXPECT_TRUE((w.array() == w0.array()).all() && (s.array() == s0.array()).all() && (t.array() == t0.array()).all())
          << k->name;
      // A batch of 44 queries: a copy that takes multiples of 4 ends it in a half chunk, the
      // others pad to 48; either way the first 44 are the same bits as in the batch of 48.
      const long q = 44, qk = (q + k->query_multiple - 1) / k->query_multiple * k->query_multiple;
      EXPECT_TRUE(k->query_multiple == 4 || k->query_multiple == 8) << k->name;
      Eigen::MatrixXd zk = Eigen::MatrixXd::Zero(qk, d), Ck(qk, n);
      zk.topRows(q) = zq.topRows(q);
      Eigen::VectorXd wk(qk), sk(qk), tk(qk);
      k->cross(zk.data(), qk, d, Z.data(), n, se, Ck.data());
      k->forms(Ck.data(), qk, qk, alpha.data(), L.data(), n, u.data(), scratch.data(), wk.data(), sk.data(), tk.data());
      EXPECT_TRUE((Ck.topRows(q).array() == C0.topRows(q).array()).all()) << k->name;
      EXPECT_TRUE((wk.head(q).array() == w0.head(q).array()).all() && (sk.head(q).array() == s0.head(q).array()).all() &&
                  (tk.head(q).array() == t0.head(q).array()).all())
          << k->name;
    }
  }
#if defined(__x86_64__)
  // With AVX the batches end in half chunks: that path is what the lines above test.
  if (const kernels::Table* v3 = kernels::by_name("x86-64-v3")) {
    EXPECT_EQ(v3->query_multiple, 4);
  }
#endif
  EXPECT_EQ(kernels::by_name("baseline")->query_multiple, 8);
}

// Candidates on both sides of the w = -5 switch, far in the tail, at zero variance, and in every
// position of batches of several sizes: every copy gives the same bits, a candidate's value does
// not depend on its batch, the tail is the scalar log_ei_h's, and the rest is log EI.
TEST(Kernels, EveryCopyGivesTheSameLogEiBitsWhateverTheBatch) {
  Rng rng(21);
  const double y_min = 1.5;
  std::vector<double> mean, sd;
  for (int i = 0; i < 203; ++i) {
    const double s = i % 17 == 0 ? 0.0 : std::exp(rng.uniform(-8, 2));
    const double w = i % 5 == 0 ? rng.uniform(-60, -5) : rng.uniform(-7, 4);  // w = (y_min - mean) / sd
    sd.push_back(s);
    mean.push_back(s > 0 ? y_min - w * s : y_min + rng.uniform(-1, 1));
  }
  mean.push_back(y_min + 1e6);  // w of about -1e8 at sd 0.01
  sd.push_back(0.01);
  const long q = static_cast<long>(mean.size());
  std::vector<double> ref(static_cast<std::size_t>(q));
  kernels::by_name("baseline")->log_ei(mean.data(), sd.data(), q, y_min, ref.data());
  for (long i = 0; i < q; ++i) {
    const double s = sd[static_cast<std::size_t>(i)], imp = y_min - mean[static_cast<std::size_t>(i)];
    const double got = ref[static_cast<std::size_t>(i)];
    if (!(s > 0)) {
      if (imp > 0) {
        EXPECT_DOUBLE_EQ(got, std::log(imp)) << i;
      } else {
        EXPECT_EQ(got, -std::numeric_limits<double>::infinity()) << i;
      }
    } else if (imp / s <= -5.0) {
      EXPECT_EQ(got, log_ei_h(imp / s, s)) << i;  // the same operations, so the same bits
    } else {
      const double expect = std::log(s * ei_h(imp / s));
      EXPECT_NEAR(got, expect, 1e-13 * (1 + std::abs(expect))) << i;
    }
  }
  for (const auto* k : available()) {
    for (long batch : {1L, 7L, 8L, 20L, 24L, 203L}) {
      std::vector<double> out(static_cast<std::size_t>(q));
      for (long i0 = 0; i0 < q; i0 += batch) {
        const long len = std::min(batch, q - i0);
        k->log_ei(mean.data() + i0, sd.data() + i0, len, y_min, out.data() + i0);
      }
      long differ = 0;
      for (long i = 0; i < q; ++i) differ += out[static_cast<std::size_t>(i)] != ref[static_cast<std::size_t>(i)];
      EXPECT_EQ(differ, 0) << k->name << ", batches of " << batch;
    }
  }
}

// Sizes below one chunk of eight, with every partial last chunk (30 rows), and ml mode's (75).
TEST(Kernels, EveryCopyGivesTheSameLikelihoodBits) {
  const int d = 4;
  for (int n : {6, 30, 75}) {
    Rng rng(5);
    Eigen::MatrixXd S(n, d);
    Eigen::VectorXd ys(n);
    for (int i = 0; i < S.size(); ++i) S.data()[i] = rng.uniform(-1, 1);
    for (int i = 0; i < n; ++i) ys[i] = std::sin(3 * S(i, 0)) + S(i, 1) * S(i, 2);
    ys = (ys.array() - ys.mean()) / std::sqrt((ys.array() - ys.mean()).square().mean());
    kernels::LikelihoodData data;
    data.S = S.data();
    data.ys = ys.data();
    data.n = n;
    data.d = d;
    data.constant_trend = true;
    data.nugget = 1e-6;
    for (bool matern : {true, false}) {
      for (bool with_nugget : {false, true}) {
        data.matern52 = matern;
        data.with_nugget = with_nugget;
        const Eigen::Matrix<double, 5, 1> theta(0.2, -0.3, 0.5, 1.0, std::log(1e-5));
        double f0 = 0;
        Eigen::Matrix<double, 5, 1> g0, g;
        bool first = true;
        for (const auto* k : available()) {
          void* ws = k->likelihood_create(data);
          g.setZero();
          const double f = k->likelihood_eval(ws, theta.data(), g.data());
          k->likelihood_destroy(ws);
          ASSERT_TRUE(std::isfinite(f)) << k->name << ", n = " << n;
          if (first) {
            f0 = f;
            g0 = g;
            first = false;
          }
          EXPECT_EQ(f, f0) << k->name << ", n = " << n;
          EXPECT_TRUE((g.array() == g0.array()).all()) << k->name << ", n = " << n;
        }
      }
    }
  }
}
