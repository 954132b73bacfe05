// The body of every copy of the Kriging kernels (kernels.hpp). Included by kernels_*.cpp, each
// compiled with its own -march, with EGOMPC_KERNEL_NS naming its namespace and Eigen renamed
// (-DEigen=...) so that none of its template code is shared with another copy. Only raw
// pointers cross the interface; no standard-library container is used here.
#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/gp/kernels.hpp"
#include "engine/gp/vector_math.hpp"

namespace egompc::engine::kernels::EGOMPC_KERNEL_NS {

namespace {

using V = Vec8d;
constexpr long kChunk = 8;
constexpr long kRows = 6;

inline V sqrt8(V x) {
  V r;
  for (int i = 0; i < 8; ++i) r[i] = __builtin_sqrt(x[i]);
  return r;
}

void cross(const double* zq, long qp, long d, const double* Z, long n, bool se, double* C) {
  for (long j = 0; j < n; ++j) {
    for (long q0 = 0; q0 < qp; q0 += kChunk) {
      V diff = load8(zq + q0) - Z[j];
      V acc = diff * diff;
      for (long k = 1; k < d; ++k) {
        diff = load8(zq + k * qp + q0) - Z[j + k * n];
        acc += diff * diff;
      }
      double* out = C + j * qp + q0;
      if (se) {
        store8(out, exp_nonpositive(-0.5 * acc));  // eq. 9
      } else {
        const V r = sqrt8(5.0 * acc);              // Matern 5/2
        const V e = exp_nonpositive(-r);
        store8(out, (1.0 + r + r * r / 3.0) * e);
      }
    }
  }
}

// A batch's prediction needs, for each query with cross-correlations c, the mean's w = alpha' c
// and the variance's s = ||L^-1 c||^2 and, for ordinary Kriging, t = u' L^-1 c. Each query has
// its own lane, so its result does not depend on its batch. L^-1 is lower triangular, so the
// sums over j stop at the diagonal: half the work of a dense product, and no packing. Rows of
// L^-1 go in blocks of kRows = 6 whose partial sums stay in registers while each chunk of a
// column of C is loaded once per block; kGroup chunks of 8 queries share each load of L^-1.
// Measured against Eigen's GEMM + norms (n = 20..80, batches of 20 and 100): 2.0 to 4.0x.
template <int kGroup>
void forms_group(const double* C, long ldc, long q0, const double* alpha, const double* Li, long n, const double* u,
                 double* w, double* s, double* t) {
  V ww[kGroup], ss[kGroup], tt[kGroup];
  for (int g = 0; g < kGroup; ++g) ww[g] = ss[g] = tt[g] = V{};
  for (long j = 0; j < n; ++j)
    for (int g = 0; g < kGroup; ++g) ww[g] += alpha[j] * load8(C + j * ldc + q0 + g * kChunk);
  long i0 = 0;
  for (; i0 + kRows <= n; i0 += kRows) {
    V a[kRows][kGroup];
    for (auto& row : a)
      for (V& x : row) x = V{};
    for (long j = 0; j < i0 + kRows; ++j) {  // Li(i0 + r, j) = 0 for j > i0 + r
      const double* l = Li + j * n + i0;
      for (int g = 0; g < kGroup; ++g) {
        const V c = load8(C + j * ldc + q0 + g * kChunk);
        for (long r = 0; r < kRows; ++r) a[r][g] += l[r] * c;
      }
    }
    for (long r = 0; r < kRows; ++r)
      for (int g = 0; g < kGroup; ++g) {
        ss[g] += a[r][g] * a[r][g];
        tt[g] += u[i0 + r] * a[r][g];
      }
  }
  for (; i0 < n; ++i0) {  // the last n mod kRows rows
    for (int g = 0; g < kGroup; ++g) {
      V a = V{};
      for (long j = 0; j <= i0; ++j) a += Li[j * n + i0] * load8(C + j * ldc + q0 + g * kChunk);
      ss[g] += a * a;
      tt[g] += u[i0] * a;
    }
  }
  for (int g = 0; g < kGroup; ++g) {
    store8(w + q0 + g * kChunk, ww[g]);
    store8(s + q0 + g * kChunk, ss[g]);
    store8(t + q0 + g * kChunk, tt[g]);
  }
}

// Groups of 3 chunks (6 x 3 partial sums measured 10% faster than 6 x 1 at n = 55 and 24
// queries, an ARS batch of 20 padded), then single chunks.
void forms(const double* C, long ldc, long q, const double* alpha, const double* Li, long n, const double* u,
           double* w, double* s, double* t) {
  long q0 = 0;
  for (; q0 + 3 * kChunk <= q; q0 += 3 * kChunk) forms_group<3>(C, ldc, q0, alpha, Li, n, u, w, s, t);
  for (; q0 < q; q0 += kChunk) forms_group<1>(C, ldc, q0, alpha, Li, n, u, w, s, t);
}

// ---------------------------------------------------------------- likelihood

using Matrix = Eigen::MatrixXd;
using Vector = Eigen::VectorXd;

struct Likelihood {
  LikelihoodData data;
  Matrix S, Z, Q, R, A, L, Linv, W, Cf, M, MZ;
  Vector ys, sq, w, u, a, m1, dl;
};

void* likelihood_create(const LikelihoodData& d) {
  auto* lk = new Likelihood;
  lk->data = d;
  lk->S = Eigen::Map<const Matrix>(d.S, d.n, d.d);
  lk->ys = Eigen::Map<const Vector>(d.ys, d.n);
  lk->data.S = nullptr;
  lk->data.ys = nullptr;
  return lk;
}

void likelihood_destroy(void* p) { delete static_cast<Likelihood*>(p); }

// Cholesky of R + added I; the smallest eigenvalue is then at least `added`, so every squared
// pivot must be too: demand half of it, and never less than the rounding level 8 n eps.
bool cholesky(Likelihood& k, double added) {
  k.A = k.R;
  k.A.diagonal().array() += added;
  Eigen::LLT<Eigen::Ref<Matrix>> llt(k.A);
  if (llt.info() != Eigen::Success) return false;
  k.L = k.A.triangularView<Eigen::Lower>();
  const double floor =
      std::max(0.5 * added, 8.0 * static_cast<double>(k.R.rows()) * std::numeric_limits<double>::epsilon());
  return (k.L.diagonal().array().square() > floor).all();
}

double likelihood_eval(void* p, const double* theta, double* grad) {
  Likelihood& k = *static_cast<Likelihood*>(p);
  const LikelihoodData& o = k.data;
  const int n = o.n, d = o.d, np = d + (o.with_nugget ? 1 : 0);
  const Vector ls = Eigen::Map<const Vector>(theta, d).array().exp();
  const double nugget = o.with_nugget ? std::exp(theta[d]) : o.nugget;
  k.Z = (k.S.array().rowwise() / ls.transpose().array()).matrix();
  k.sq = k.Z.rowwise().squaredNorm();
  // Squared distances between the rows of Z, exact zeros on the diagonal.
  k.Q.noalias() = -2.0 * (k.Z * k.Z.transpose());
  k.Q.colwise() += k.sq;
  k.Q.rowwise() += k.sq.transpose();
  k.Q = k.Q.cwiseMax(0.0);
  k.Q.diagonal().setZero();
  if (o.matern52) {
    const Eigen::ArrayXXd r = (5.0 * k.Q.array()).sqrt();
    k.R = ((1.0 + r + r.square() / 3.0) * (-r).exp()).matrix();
  } else {
    k.R = (-0.5 * k.Q.array()).exp();
  }
  bool ok = false;
  for (double j = o.initial_jitter; j <= o.max_jitter * (1.0 + 1e-12); j *= 10.0) {
    if (cholesky(k, nugget + j)) {
      ok = true;
      break;
    }
  }
  if (!ok) {
    for (int i = 0; i < np; ++i) grad[i] = 0.0;
    return std::numeric_limits<double>::infinity();
  }
  const auto Lt = k.L.triangularView<Eigen::Lower>();
  k.w = Lt.solve(k.ys);
  if (o.constant_trend) {
    k.u = Lt.solve(Vector::Ones(n));
    k.w -= (k.u.dot(k.w) / k.u.squaredNorm()) * k.u;
  }
  const double sigma2 = std::max(k.w.squaredNorm() / n, std::numeric_limits<double>::min());
  const double nll = 0.5 * n * std::log(sigma2) + k.L.diagonal().array().log().sum();
  // Gradient: dl/dlog l_k = 1/2 sum_ij W_ij C_ij (z_ik - z_jk)^2,  W = a a'/sigma2 - R^-1, with
  // C = R for the squared exponential and C = 5/3 (1 + r) exp(-r), r = sqrt(5 q), for Matern 5/2.
  k.a = k.L.transpose().triangularView<Eigen::Upper>().solve(k.w);
  k.Linv.setIdentity(n, n);
  Lt.solveInPlace(k.Linv);
  k.W.noalias() = -k.Linv.transpose() * k.Linv;
  k.W.noalias() += (k.a / sigma2) * k.a.transpose();
  if (o.matern52) {
    const Eigen::ArrayXXd r = (5.0 * k.Q.array()).sqrt();
    k.Cf = ((5.0 / 3.0) * (1.0 + r) * (-r).exp()).matrix();
  } else {
    k.Cf = k.R;
  }
  k.M = k.W.cwiseProduct(k.Cf);
  k.m1 = k.M.rowwise().sum();
  k.MZ.noalias() = k.M * k.Z;
  // sum_ij M_ij (z_ik - z_jk)^2 = 2 sum_i z_ik^2 (M 1)_i - 2 z_k' M z_k
  k.dl = k.Z.array().square().matrix().transpose() * k.m1 - (k.Z.array() * k.MZ.array()).colwise().sum().matrix().transpose();
  for (int i = 0; i < d; ++i) grad[i] = -k.dl[i];  // minimize -l
  // dl/dlog(nugget) = 1/2 tr(W dR), dR = nugget I
  if (o.with_nugget) grad[d] = -0.5 * nugget * k.W.trace();
  return nll;
}

}  // namespace

extern const Table table;
const Table table = {EGOMPC_KERNEL_NAME, cross, forms, likelihood_create, likelihood_eval, likelihood_destroy};

}  // namespace egompc::engine::kernels::EGOMPC_KERNEL_NS
