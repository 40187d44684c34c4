// SPDX-License-Identifier: GPL-3.0-or-later
// One-dimensional B-spline basis over a knot vector (open or periodic).
//
// Conventions (docs/architecture.md):
//  - open: `knots` is the full vector of n + degree + 1 non-decreasing values;
//    the domain is [t_degree, t_n];
//  - periodic: `knots` holds the n + 1 flat knots of one period, t_n = t_0 + T;
//    the extended vector is its periodic extension, shifted so that the first
//    non-empty span is influenced by poles 0..degree (OpenCASCADE's order).
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace dnurbs {

class KnotVector {
public:
    static constexpr int kMaxDegree = 5;

    KnotVector() = default;
    // n: number of control points. Throws InvalidArgument on bad input.
    KnotVector(const std::vector<double>& knots, int degree, int n, bool periodic);

    int degree() const { return p_; }
    int count() const { return n_; }            // number of control points
    bool periodic() const { return periodic_; }
    double domain_start() const { return ext_[p_]; }
    double domain_end() const { return ext_[end_index_]; }
    const std::vector<double>& user_knots() const { return user_; }
    const std::vector<double>& extended() const { return ext_; }

    // Indices s (into extended()) of the non-empty spans [ext[s], ext[s+1]]
    // inside the domain, in increasing order: one finite element each.
    const std::vector<int>& spans() const { return spans_; }

    // Span containing u (u clamped into the domain; the end belongs to the
    // last span). For periodic vectors u is first wrapped into the domain.
    int find_span(double u) const;
    double wrap(double u) const;

    // Basis functions N_{s-p..s} and their derivatives up to `nder` at u in
    // span s: ders(k, r) = d^k N_{s-p+r} / du^k, ders is (nder+1) x (p+1).
    void evaluate(int s, double u, int nder, Eigen::Ref<Eigen::MatrixXd> ders) const;

    // Number of basis functions in the extended numbering (n + p if periodic).
    int basis_count() const { return periodic_ ? n_ + p_ : n_; }
    // Control point index of basis function `b` (extended numbering).
    int pole_of(int b) const { return periodic_ ? b % n_ : b; }

private:
    int p_ = 0, n_ = 0;
    bool periodic_ = false;
    std::vector<double> user_;
    std::vector<double> ext_;
    std::vector<int> spans_;
    int end_index_ = 0;   // index in ext_ of the domain's end
};

}  // namespace dnurbs
