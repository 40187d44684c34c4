// SPDX-License-Identifier: GPL-3.0-or-later
#include "dnurbs/physics.hpp"

#include <omp.h>

#include <algorithm>
#include <exception>

#include "dnurbs/errors.hpp"
#include "dnurbs/kronecker.hpp"

namespace dnurbs {

Patch::Patch(Model m, Material mat, std::array<int, 3> nq)
    : model(std::move(m)), material(mat), elements(model, nq) {
    material.validate(model.dim());
}

Physics::Physics(std::vector<Patch>& patches, bool frozen) : patches_(patches), frozen_(frozen) {
    require(!patches_.empty(), "simulation: at least one model is needed");
    ndof_ = 0;
    state_.resize(patches_.size());
    combined_.resize(patches_.size());
    s_prev_.resize(patches_.size());
    for (size_t k = 0; k < patches_.size(); ++k) {
        patches_[k].offset = ndof_;
        ndof_ += patches_[k].model.ndof();
        state_[k].resize(size_t(patches_[k].elements.size()));
        combined_[k].resize(size_t(patches_[k].elements.size()));
        s_prev_[k].resize(size_t(patches_[k].elements.size()));
    }
    load_.setZero(ndof_);
    cross_.setZero(ndof_);
    set_threads(1);
}

Physics::~Physics() = default;

void Physics::set_threads(int n) {
    require(n >= 1 && n <= 256, "threads: must be between 1 and 256");
    threads_ = n;
    scratch_.assign(size_t(n), Eigen::VectorXd());
    if (kron_) kron_->set_threads(n);
}

int Physics::element_count() const {
    int n = 0;
    for (const auto& p : patches_) n += p.elements.size();
    return n;
}

// Exceptions must not leave an OpenMP region (that aborts the process):
// the first one is kept and rethrown after the loop.
template <class F>
void Physics::for_elements(F&& f) const {
    std::exception_ptr error;
    for (size_t k = 0; k < patches_.size() && !error; ++k) {
        const int ne = patches_[k].elements.size();
#pragma omp parallel for schedule(dynamic, 8) num_threads(threads_)
        for (int e = 0; e < ne; ++e) {
            try {
                f(int(k), e, omp_get_thread_num());
            } catch (...) {
#pragma omp critical(dnurbs_element_error)
                if (!error) error = std::current_exception();
            }
        }
    }
    if (error) std::rethrow_exception(error);
}

bool Physics::weights_changed(const Eigen::VectorXd& p) const {
    if (frozen_weights_.size() != ndof_ / 4) return true;
    for (int i = 0; i < ndof_ / 4; ++i)
        if (p[4 * i + 3] != frozen_weights_[i]) return true;
    return false;
}

namespace {

Eigen::MatrixXd gather(const Eigen::VectorXd& x, const std::vector<int>& cp, int offset) {
    Eigen::MatrixXd out(Eigen::Index(cp.size()), 4);
    for (size_t i = 0; i < cp.size(); ++i)
        out.row(Eigen::Index(i)) = x.segment<4>(offset + 4 * cp[i]).transpose();
    return out;
}

void scatter(const Eigen::MatrixXd& yl, const std::vector<int>& cp, int offset, Eigen::VectorXd& y) {
    for (size_t i = 0; i < cp.size(); ++i) y.segment<4>(offset + 4 * cp[i]) += yl.row(Eigen::Index(i)).transpose();
}

}  // namespace

void Physics::update(const Eigen::VectorXd& p, const Loads& loads) {
    require(p.size() == ndof_, "simulation: coordinate vector has the wrong size");
    const bool refresh = !frozen_ || !have_now_ || weights_changed(p);
    const bool loads_same = loads_valid_ && loads.force == loads_cached_.force &&
                            loads.pressure == loads_cached_.pressure;
    const bool need_loads = !frozen_ || refresh || !loads_same || loads.pressure != 0.0;
    const bool dyn = !frozen_;
    const bool first = !have_now_ || !history_valid_;
    std::vector<Eigen::VectorXd> part_load(static_cast<size_t>(threads_)), part_cross(static_cast<size_t>(threads_));
    if (!refresh && !need_loads && !dyn) return;
    std::vector<Eigen::VectorXd> pks;
    for (const Patch& patch : patches_) pks.push_back(p.segment(patch.offset, patch.model.ndof()));
    std::vector<Eigen::VectorXd> part_mp(static_cast<size_t>(threads_));
    for (auto& v : part_mp) v.setZero(ndof_);
    for (auto& v : part_load) v.setZero(ndof_);
    for (auto& v : part_cross) v.setZero(ndof_);
    std::vector<Eigen::VectorXd> pks_prev;
    if (loads.p_prev)
        for (const Patch& patch : patches_) pks_prev.push_back(loads.p_prev->segment(patch.offset, patch.model.ndof()));

    for_elements([&](int k, int e, int t) {
        const Patch& patch = patches_[size_t(k)];
        const Element& el = patch.elements.elements()[size_t(e)];
        ElementState& st = state_[size_t(k)][size_t(e)];
        const Eigen::VectorXd& pk = pks[size_t(k)];
        ElementRequest req;
        req.weights = dyn;
        req.mass = req.damping = req.stiffness = refresh;
        req.force = loads.force.isZero() ? nullptr : &loads.force;
        req.pressure = loads.pressure;
        if (!refresh && !need_loads) return;
        // Dynamic weights: an element whose control points have hardly moved
        // since its matrices were formed keeps them (lazy_tolerance > 0).
        if (dyn && lazy_tol_ > 0 && !first && st.formed.size()) {
            const Eigen::MatrixXd pl = gather(p, el.cp, patch.offset);
            const double dpos = (pl.leftCols<3>() - st.formed.leftCols<3>()).cwiseAbs().maxCoeff();
            const double dw = (pl.col(3) - st.formed.col(3)).cwiseQuotient(st.formed.col(3)).cwiseAbs().maxCoeff();
            if (dpos <= lazy_tol_ * st.size && dw <= lazy_tol_) {
                st.prev = st.now;  // constant over this step
                const Eigen::MatrixXd pml = gather(loads.p_prev ? *loads.p_prev : p, el.cp, patch.offset);
                Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(Eigen::Index(el.cp.size()), 4);
                st.now.M.apply(pml, yl);  // ∫μ Jᵀ s⁻ ≈ M p⁻ with the kept J
                scatter(yl, el.cp, patch.offset, part_cross[size_t(t)]);
                yl.setZero();
                st.now.M.apply(pl, yl);
                scatter(yl, el.cp, patch.offset, part_mp[size_t(t)]);
                if (st.load.size()) scatter(st.load, el.cp, patch.offset, part_load[size_t(t)]);
                s_prev_[size_t(k)][size_t(e)].resize(0, 0);  // next formation evaluates s⁻ afresh
                return;
            }
        }
        Eigen::MatrixXd s_given;
        if (dyn && loads.cross && s_prev_[size_t(k)][size_t(e)].size() > 0 && !first) {
            req.s_prev = &s_prev_[size_t(k)][size_t(e)];
        } else if (dyn && loads.cross && loads.p_prev) {
            // History lost (restart, sub-steps): evaluate s(t - Δt) afresh.
            s_given.resize(el.nqp(), 3);
            LocalJacobian J;
            for (int q = 0; q < el.nqp(); ++q) {
                patch.model.local_jacobian(el.basis[size_t(q)], pks_prev[size_t(k)], 0, J);
                s_given.row(q) = J.s.row(0);
            }
            req.s_prev = &s_given;
        }
        ElementResult res;
        element_matrices(patch.model, el, pk, patch.material, req, res);
        if (refresh) {
            if (dyn && !first) st.prev = std::move(st.now);
            st.now.M = std::move(res.M);
            st.now.D = std::move(res.D);
            st.now.K = std::move(res.K);
            st.now.damping_scales_mass = res.damping_scales_mass;
            st.now.damping_scale = res.damping_scale;
            if (dyn && lazy_tol_ > 0) {
                st.formed = gather(p, el.cp, patch.offset);
                const Eigen::MatrixXd xyz = st.formed.leftCols<3>();
                st.size = (xyz.colwise().maxCoeff() - xyz.colwise().minCoeff()).norm() + 1e-300;
                st.load = res.force;
            }
        }
        if (res.force.size()) scatter(res.force, el.cp, patch.offset, part_load[size_t(t)]);
        if (dyn && loads.cross) {
            if (req.s_prev) {
                scatter(res.cross, el.cp, patch.offset, part_cross[size_t(t)]);
            } else {
                // No history: s(t - Δt) = s(t), so the term is M(t) p(t).
                Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(Eigen::Index(el.cp.size()), 4);
                st.now.M.apply(gather(p, el.cp, patch.offset), yl);
                scatter(yl, el.cp, patch.offset, part_cross[size_t(t)]);
            }
        }
        if (dyn) {
            s_prev_[size_t(k)][size_t(e)] = std::move(res.s_now);
            Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(Eigen::Index(el.cp.size()), 4);
            st.now.M.apply(gather(p, el.cp, patch.offset), yl);
            scatter(yl, el.cp, patch.offset, part_mp[size_t(t)]);
        }
    });
    if (need_loads) {
        load_.setZero(ndof_);
        for (const auto& v : part_load) load_ += v;
        loads_cached_ = loads;
        loads_valid_ = true;
    }
    if (dyn) {
        cross_.setZero(ndof_);
        for (const auto& v : part_cross) cross_ += v;
        mp_prev_ = first ? Eigen::VectorXd() : std::move(mp_now_);
        mp_now_.setZero(ndof_);
        for (const auto& v : part_mp) mp_now_ += v;
    }
    if (refresh && frozen_) {
        frozen_weights_.resize(ndof_ / 4);
        for (int i = 0; i < ndof_ / 4; ++i) frozen_weights_[i] = p[4 * i + 3];
        kron_.reset();
        if (patches_.size() == 1 && KroneckerOperator::applicable(patches_[0]))
            kron_ = std::make_unique<KroneckerOperator>(patches_[0]);
        if (kron_) kron_->set_threads(threads_);
    }
    have_prev_ = dyn && !first;
    have_now_ = true;
    history_valid_ = true;
}

// The matrices behind a M + b D + c K with their coefficients, extrapolated
// (eq. 30) when asked and possible: 2 X(t) - X(t - Δt).
int Physics::terms_of(const ElementState& st, double a, double b, double c, bool extrapolate,
                      const Blocks** terms, double* coeffs) const {
    const bool ex = extrapolate && have_prev_;
    const ElementResult& now = st.now;
    const double bm = now.damping_scales_mass ? b * now.damping_scale : 0.0;
    int n = 0;
    auto add = [&](const Blocks& X, const Blocks& Xprev, double coeff) {
        if (coeff == 0.0 || X.S.size() == 0) return;
        terms[n] = &X;
        coeffs[n++] = ex ? 2.0 * coeff : coeff;
        if (ex) {
            terms[n] = &Xprev;
            coeffs[n++] = -coeff;
        }
    };
    add(now.M, st.prev.M, a + bm);
    if (!now.damping_scales_mass) add(now.D, st.prev.D, b);
    add(now.K, st.prev.K, c);
    return n;
}

void Physics::apply(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                    bool extrapolate) const {
    require(have_now_, "simulation: matrices used before they were formed");
    y.setZero(ndof_);
    if (kron_) {
        kron_->apply(a, b, c, x, y);
        return;
    }
    for (auto& v : scratch_) v.setZero(ndof_);
    for_elements([&](int k, int e, int t) {
        const Patch& patch = patches_[size_t(k)];
        const Element& el = patch.elements.elements()[size_t(e)];
        const Blocks* terms[6];
        double coeffs[6];
        const int n = terms_of(state_[size_t(k)][size_t(e)], a, b, c, extrapolate, terms, coeffs);
        const Eigen::MatrixXd xl = gather(x, el.cp, patch.offset);
        Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(Eigen::Index(el.cp.size()), 4);
        for (int i = 0; i < n; ++i) terms[i]->apply(xl, yl, coeffs[i]);
        scatter(yl, el.cp, patch.offset, scratch_[size_t(t)]);
    });
    for (const auto& v : scratch_) y += v;
}

void Physics::combine(double a, double b, double c, bool extrapolate) {
    require(have_now_, "simulation: matrices used before they were formed");
    kron_abc_ = {a, b, c};
    if (kron_) return;
    for_elements([&](int k, int e, int) {
        const Blocks* terms[6];
        double coeffs[6];
        const ElementState& st = state_[size_t(k)][size_t(e)];
        const int n = terms_of(st, a, b, c, extrapolate, terms, coeffs);
        const int nloc = int(patches_[size_t(k)].elements.elements()[size_t(e)].cp.size());
        combined_[size_t(k)][size_t(e)].assign_combination(terms, coeffs, n, nloc, !frozen_);
    });
}

void Physics::apply_combined(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    y.setZero(ndof_);
    if (kron_) {
        kron_->apply(kron_abc_[0], kron_abc_[1], kron_abc_[2], x, y);
        return;
    }
    for (auto& v : scratch_) v.setZero(ndof_);
    for_elements([&](int k, int e, int t) {
        const Patch& patch = patches_[size_t(k)];
        const Element& el = patch.elements.elements()[size_t(e)];
        Eigen::MatrixXd yl = Eigen::MatrixXd::Zero(Eigen::Index(el.cp.size()), 4);
        combined_[size_t(k)][size_t(e)].apply(gather(x, el.cp, patch.offset), yl);
        scatter(yl, el.cp, patch.offset, scratch_[size_t(t)]);
    });
    for (const auto& v : scratch_) y += v;
}

Eigen::VectorXd Physics::cross(bool extrapolate) const {
    if (extrapolate && have_prev_ && mp_prev_.size() == ndof_) return 2.0 * cross_ - mp_prev_;
    return cross_;
}

std::vector<Eigen::Matrix4d> Physics::combined_point_blocks() const {
    std::vector<Eigen::Matrix4d> blocks(size_t(ndof_ / 4), Eigen::Matrix4d::Zero());
    if (kron_) {
        const Eigen::VectorXd d = kron_->diagonal(kron_abc_[0], kron_abc_[1], kron_abc_[2]);
        for (int i = 0; i < ndof_ / 4; ++i) blocks[size_t(i)].diagonal() = d.segment<4>(4 * i);
        return blocks;
    }
    for (size_t k = 0; k < patches_.size(); ++k) {
        const Patch& patch = patches_[k];
        for (int e = 0; e < patch.elements.size(); ++e) {
            const Element& el = patch.elements.elements()[size_t(e)];
            const Blocks& A = combined_[k][size_t(e)];
            for (size_t i = 0; i < el.cp.size(); ++i) {
                Eigen::Matrix4d& B = blocks[size_t(patch.offset / 4 + el.cp[i])];
                const Eigen::Index ii = Eigen::Index(i);
                for (int x = 0; x < 3; ++x) B(x, x) += A.S(ii, ii);
                if (!A.has_weights()) continue;
                for (int x = 0; x < 3; ++x) {
                    B(x, 3) += A.P[x](ii, ii);
                    B(3, x) += A.P[x](ii, ii);
                }
                B(3, 3) += A.Q(ii, ii);
            }
        }
    }
    return blocks;
}

Eigen::VectorXd Physics::combined_diagonal() const {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(ndof_);
    if (kron_) return kron_->diagonal(kron_abc_[0], kron_abc_[1], kron_abc_[2]);
    for (size_t k = 0; k < patches_.size(); ++k) {
        const Patch& patch = patches_[k];
        for (int e = 0; e < patch.elements.size(); ++e) {
            const Element& el = patch.elements.elements()[size_t(e)];
            const Blocks& A = combined_[k][size_t(e)];
            for (size_t i = 0; i < el.cp.size(); ++i) {
                const int g = patch.offset + 4 * el.cp[i];
                for (int x = 0; x < 3; ++x) d[g + x] += A.S(Eigen::Index(i), Eigen::Index(i));
                if (A.has_weights()) d[g + 3] += A.Q(Eigen::Index(i), Eigen::Index(i));
            }
        }
    }
    return d;
}

SparseMatrix Physics::assemble(double a, double b, double c, bool extrapolate) const {
    require(have_now_, "matrices: formed before use");
    std::vector<Eigen::Triplet<double>> trip;
    for (size_t k = 0; k < patches_.size(); ++k) {
        const Patch& patch = patches_[k];
        for (int e = 0; e < patch.elements.size(); ++e) {
            const Element& el = patch.elements.elements()[size_t(e)];
            Blocks A;
            const Blocks* terms[6];
            double coeffs[6];
            const int nt = terms_of(state_[k][size_t(e)], a, b, c, extrapolate, terms, coeffs);
            const int n = int(el.cp.size());
            A.assign_combination(terms, coeffs, nt, n, !frozen_);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const int gi = patch.offset + 4 * el.cp[size_t(i)];
                    const int gj = patch.offset + 4 * el.cp[size_t(j)];
                    for (int x = 0; x < 3; ++x) trip.emplace_back(gi + x, gj + x, A.S(i, j));
                    if (!A.has_weights()) continue;
                    for (int x = 0; x < 3; ++x) {
                        trip.emplace_back(gi + x, gj + 3, A.P[x](i, j));
                        trip.emplace_back(gj + 3, gi + x, A.P[x](i, j));
                    }
                    trip.emplace_back(gi + 3, gj + 3, A.Q(i, j));
                }
        }
    }
    SparseMatrix S(ndof_, ndof_);
    S.setFromTriplets(trip.begin(), trip.end());
    return S;
}

}  // namespace dnurbs
