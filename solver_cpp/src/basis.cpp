// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/basis.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dnurbs/errors.hpp"

namespace dnurbs {
namespace {

std::string fmt(double x) {
    std::ostringstream os;
    os.precision(17);
    os << x;
    return os.str();
}

// The messages below are built only on failure: formatting them for every knot
// cost more than the rest of a small model's construction.
void check_knot_values(const std::vector<double>& t) {
    for (size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i])) throw InvalidArgument("knots: value " + std::to_string(i) + " is not finite");
        if (i > 0 && !(t[i] >= t[i - 1]))
            throw InvalidArgument("knots: decreasing at index " + std::to_string(i) + " (" + fmt(t[i - 1]) +
                                  " > " + fmt(t[i]) + ")");
    }
}

// Longest run of equal values among t[first..last).
int max_run(const std::vector<double>& t, size_t first, size_t last, size_t* where) {
    int best = 0;
    for (size_t i = first; i < last;) {
        size_t j = i;
        while (j < last && t[j] == t[i]) ++j;
        if (int(j - i) > best) {
            best = int(j - i);
            *where = i;
        }
        i = j;
    }
    return best;
}

}  // namespace

KnotVector::KnotVector(const std::vector<double>& knots, int degree, int n, bool periodic)
    : p_(degree), n_(n), periodic_(periodic), user_(knots) {
    require(degree >= 1 && degree <= kMaxDegree,
            "degree: must be between 1 and " + std::to_string(kMaxDegree) + ", got " +
                std::to_string(degree));
    require(n >= degree + 1, "poles: " + std::to_string(n) + " control points are too few for degree " +
                                 std::to_string(degree) + " (need at least " +
                                 std::to_string(degree + 1) + ")");
    check_knot_values(knots);
    size_t where = 0;
    if (!periodic) {
        require(int(knots.size()) == n + degree + 1,
                "knots: expected n + degree + 1 = " + std::to_string(n + degree + 1) +
                    " values for " + std::to_string(n) + " poles of degree " + std::to_string(degree) +
                    ", got " + std::to_string(knots.size()));
        // A run of equal knots may be p + 1 long only at either end of the
        // vector (a clamped end); elsewhere at most p, or some basis function
        // would have no support inside the domain (or the curve would break).
        for (size_t i = 0; i < knots.size();) {
            size_t j = i;
            while (j < knots.size() && knots[j] == knots[i]) ++j;
            const int run = int(j - i);
            const bool end = i == 0 || j == knots.size();
            if (run > (end ? degree + 1 : degree))
                throw InvalidArgument("knots: value " + fmt(knots[i]) + " has multiplicity " + std::to_string(run) +
                                      ", more than " +
                                      (end ? "degree + 1 at an end" : "the degree " + std::to_string(degree) + " allows inside"));
            i = j;
        }
        require(knots[n] > knots[degree], "knots: the parametric domain [t_p, t_n] is empty");
        ext_ = knots;
        end_index_ = n;
    } else {
        require(int(knots.size()) == n + 1,
                "knots: a periodic basis with " + std::to_string(n) +
                    " poles needs the n + 1 flat knots of one period, got " +
                    std::to_string(knots.size()));
        const double T = knots[n] - knots[0];
        require(T > 0, "knots: the period t_n - t_0 must be positive");
        require(knots[size_t(n - 1)] < knots[size_t(n)],
                "knots: the last knot of the period must lie before t_n = t_0 + T");
        int run = max_run(knots, 0, size_t(n), &where);
        if (run > degree)
            throw InvalidArgument("knots: a periodic knot (" + fmt(knots[where]) + ") has multiplicity " +
                                  std::to_string(run) + ", more than the degree " + std::to_string(degree) +
                                  " allows");
        // Put the last copy of t0 at ext index p, so that the first non-empty
        // span [t0, t1] is influenced by poles 0..p whatever the multiplicity
        // m0 of t0 (OpenCASCADE's numbering, docs/conversion.md).
        int m0 = 1;
        while (m0 < n && knots[size_t(m0)] == knots[0]) ++m0;
        ext_.resize(size_t(n + 2 * degree + 1));
        for (int k = 0; k < int(ext_.size()); ++k) {
            int j = k - degree + (m0 - 1);
            int q = (j >= 0) ? j / n : -((-j + n - 1) / n);
            int r = j - q * n;
            ext_[size_t(k)] = knots[size_t(r)] + q * T;
        }
        end_index_ = degree + n;
    }
    for (int s = p_; s < end_index_; ++s)
        if (ext_[size_t(s + 1)] > ext_[size_t(s)]) spans_.push_back(s);
}

double KnotVector::wrap(double u) const {
    if (!periodic_) return u;
    const double a = domain_start(), T = domain_end() - a;
    double r = std::fmod(u - a, T);
    if (r < 0) r += T;
    return a + r;
}

int KnotVector::find_span(double u) const {
    u = wrap(u);
    // Last span whose start is <= u; u beyond the ends falls into the end spans.
    auto it = std::upper_bound(spans_.begin(), spans_.end(), u,
                               [this](double x, int s) { return x < ext_[size_t(s)]; });
    if (it == spans_.begin()) return spans_.front();
    return *(it - 1);
}

// Derivatives of the non-zero basis functions (The NURBS Book, algorithm A2.3).
void KnotVector::evaluate(int s, double u, int nder, Eigen::Ref<Eigen::MatrixXd> ders) const {
    const int p = p_;
    const std::vector<double>& U = ext_;
    double ndu[kMaxDegree + 1][kMaxDegree + 1];
    double left[kMaxDegree + 1], right[kMaxDegree + 1];
    ndu[0][0] = 1.0;
    for (int j = 1; j <= p; ++j) {
        left[j] = u - U[size_t(s + 1 - j)];
        right[j] = U[size_t(s + j)] - u;
        double saved = 0.0;
        for (int r = 0; r < j; ++r) {
            ndu[j][r] = right[r + 1] + left[j - r];
            double temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    for (int j = 0; j <= p; ++j) ders(0, j) = ndu[j][p];
    double a[2][kMaxDegree + 1];
    for (int r = 0; r <= p; ++r) {
        int s1 = 0, s2 = 1;
        a[0][0] = 1.0;
        for (int k = 1; k <= nder; ++k) {
            double d = 0.0;
            int rk = r - k, pk = p - k;
            if (k > p) {
                ders(k, r) = 0.0;
                continue;
            }
            if (r >= k) {
                a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
                d = a[s2][0] * ndu[rk][pk];
            }
            int j1 = (rk >= -1) ? 1 : -rk;
            int j2 = (r - 1 <= pk) ? k - 1 : p - r;
            for (int j = j1; j <= j2; ++j) {
                a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
                d += a[s2][j] * ndu[rk + j][pk];
            }
            if (r <= pk) {
                a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
                d += a[s2][k] * ndu[r][pk];
            }
            ders(k, r) = d;
            std::swap(s1, s2);
        }
    }
    double f = p;
    for (int k = 1; k <= nder; ++k) {
        for (int j = 0; j <= p; ++j) ders(k, j) *= f;
        f *= (p - k);
    }
}

}  // namespace dnurbs
