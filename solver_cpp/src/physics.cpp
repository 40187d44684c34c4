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
    assembled_.resize(patches_.size());
    s_prev_.resize(patches_.size());
    for (size_t k = 0; k < patches_.size(); ++k) {
        patches_[k].offset = ndof_;
        ndof_ += patches_[k].model.ndof();
        state_[k].resize(size_t(patches_[k].elements.size()));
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
    if (kron_) kron_->set_threads(n);
    for (auto& g : assembled_)
        for (AssembledOperator* op : {&g.M, &g.D, &g.K, &g.M_prev, &g.D_prev, &g.K_prev, &g.combined})
            op->set_threads(n);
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

// As for_elements, colour by colour (the patch's PairPattern colours): the
// elements running together share no control point.
template <class F>
void Physics::for_elements_by_colour(F&& f) const {
    std::exception_ptr error;
    for (size_t k = 0; k < patches_.size() && !error; ++k)
        for (const std::vector<std::vector<int>>& runs : assembled_[k].pattern->colours) {
            const int n = int(runs.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_) if (n > 1 && threads_ > 1)
            for (int g = 0; g < n; ++g) {
                try {
                    for (int e : runs[size_t(g)]) f(int(k), e, omp_get_thread_num());
                } catch (...) {
#pragma omp critical(dnurbs_element_error)
                    if (!error) error = std::current_exception();
                }
            }
            if (error) break;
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
    for (auto& v : part_load) v.setZero(ndof_);
    for (auto& v : part_cross) v.setZero(ndof_);
    std::vector<Eigen::VectorXd> pks_prev;
    if (loads.p_prev)
        for (const Patch& patch : patches_) pks_prev.push_back(loads.p_prev->segment(patch.offset, patch.model.ndof()));

    const bool fuse = fused() && refresh;
    if (fuse) {
        for (size_t k = 0; k < patches_.size(); ++k) begin_assembly(k, !first);
        if (scratch_results_.size() != size_t(threads_)) scratch_results_.resize(size_t(threads_));
    }
    auto element = [&](int k, int e, int t) {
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
        // Fresh matrices are formed in place of the previous state's (its
        // buffers are reused), after the current state becomes the previous.
        ElementResult loads_only;
        if (refresh && dyn && !first && !fuse) std::swap(st.prev, st.now);
        ElementResult& res = fuse ? scratch_results_[size_t(t)] : refresh ? st.now : loads_only;
        element_matrices(patch.model, el, pk, patch.material, req, res);
        if (fuse) {
            Assembled& g = assembled_[size_t(k)];
            g.M.add(e, res.M, 1.0);
            g.K.add(e, res.K, 1.0);
            if (!g.d_scaled) {
                if (res.damping_scales_mass)
                    g.D.add(e, res.M, res.damping_scale);
                else
                    g.D.add(e, res.D, 1.0);
            }
        }
        if (refresh && !fuse) {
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
                res.M.apply(gather(p, el.cp, patch.offset), yl);
                scatter(yl, el.cp, patch.offset, part_cross[size_t(t)]);
            }
        }
        if (dyn) std::swap(s_prev_[size_t(k)][size_t(e)], res.s_now);
    };
    if (fuse)
        for_elements_by_colour(element);
    else
        for_elements(element);
    if (need_loads) {
        load_.setZero(ndof_);
        for (const auto& v : part_load) load_ += v;
        loads_cached_ = loads;
        loads_valid_ = true;
    }
    if (refresh && frozen_) {
        frozen_weights_.resize(ndof_ / 4);
        for (int i = 0; i < ndof_ / 4; ++i) frozen_weights_[i] = p[4 * i + 3];
        kron_.reset();
        if (patches_.size() == 1 && KroneckerOperator::applicable(patches_[0]))
            kron_ = std::make_unique<KroneckerOperator>(patches_[0]);
        if (kron_) kron_->set_threads(threads_);
    }
    // The Kronecker operator replaces the assembled matrices when it applies.
    if (refresh && !kron_ && !fuse)
        for (size_t k = 0; k < patches_.size(); ++k) {
            begin_assembly(k, dyn && !first);
            assemble_patch(k);
        }
    if (dyn) {
        cross_.setZero(ndof_);
        for (const auto& v : part_cross) cross_ += v;
        mp_prev_ = first ? Eigen::VectorXd() : std::move(mp_now_);
        mp_now_.setZero(ndof_);
        for (size_t k = 0; k < patches_.size(); ++k) assembled_[k].M.apply(p, mp_now_, patches_[k].offset);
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

// The patch's pattern (built on first use), the current matrices made the
// previous ones (eq. 30) when asked, the current ones zeroed, and whether D
// will be d_scale x M (every element of uniform material, μ > 0: the rule of
// element_matrices).
void Physics::begin_assembly(size_t k, bool keep_previous) {
    Assembled& g = assembled_[k];
    const std::vector<Element>& els = patches_[k].elements.elements();
    if (!g.pattern || g.pattern->elements() != int(els.size())) {
        std::vector<const std::vector<int>*> cps;
        for (const Element& el : els) cps.push_back(&el.cp);
        g.pattern = std::make_shared<const PairPattern>(cps, patches_[k].model.ncp());
        for (AssembledOperator* op : {&g.M, &g.D, &g.K, &g.M_prev, &g.D_prev, &g.K_prev, &g.combined}) {
            *op = AssembledOperator(g.pattern, !frozen_);
            op->set_threads(threads_);
        }
        keep_previous = false;
    }
    if (keep_previous) {
        std::swap(g.M, g.M_prev);
        std::swap(g.D, g.D_prev);
        std::swap(g.K, g.K_prev);
        g.d_scale_prev = g.d_scale;
        g.d_scaled_prev = g.d_scaled;
    }
    const Material& mat = patches_[k].material;
    g.d_scaled = mat.mu > 0;
    for (const Element& el : els)
        if (el.density.size()) g.d_scaled = false;
    g.d_scale = g.d_scaled ? mat.gamma / mat.mu : 0.0;
    g.M.zero();
    g.K.zero();
    if (!g.d_scaled) g.D.zero();
}

// The current matrices from the kept element matrices.
void Physics::assemble_patch(size_t k) {
    Assembled& g = assembled_[k];
    const std::vector<ElementState>& st = state_[k];
    auto one = [](const Blocks& X, const Blocks** terms, double* coeffs, double c) {
        if (X.S.size() == 0) return 0;
        terms[0] = &X;
        coeffs[0] = c;
        return 1;
    };
    g.M.assemble([&](int e, const Blocks** t, double* c) { return one(st[size_t(e)].now.M, t, c, 1.0); });
    g.K.assemble([&](int e, const Blocks** t, double* c) { return one(st[size_t(e)].now.K, t, c, 1.0); });
    if (!g.d_scaled)
        g.D.assemble([&](int e, const Blocks** t, double* c) {
            const ElementResult& now = st[size_t(e)].now;
            return now.damping_scales_mass ? one(now.M, t, c, now.damping_scale) : one(now.D, t, c, 1.0);
        });
}

// a M + b D + c K of one patch as assembled terms, extrapolated (eq. 30:
// 2 X(t) - X(t - Δt)) when asked and possible.
int Physics::global_terms(const Assembled& g, double a, double b, double c, bool extrapolate,
                          const AssembledOperator** ops, double* coeffs) const {
    const bool ex = extrapolate && have_prev_;
    int n = 0;
    auto add = [&](const AssembledOperator& X, double coeff) {
        if (coeff == 0.0) return;
        ops[n] = &X;
        coeffs[n++] = coeff;
    };
    const double f = ex ? 2.0 : 1.0;
    add(g.M, f * (a + (g.d_scaled ? b * g.d_scale : 0.0)));
    if (!g.d_scaled) add(g.D, f * b);
    add(g.K, f * c);
    if (ex) {
        add(g.M_prev, -(a + (g.d_scaled_prev ? b * g.d_scale_prev : 0.0)));
        if (!g.d_scaled_prev) add(g.D_prev, -b);
        add(g.K_prev, -c);
    }
    return n;
}

void Physics::apply(double a, double b, double c, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                    bool extrapolate) const {
    require(have_now_, "simulation: matrices used before they were formed");
    if (kron_) {  // overwrites y
        kron_->apply(a, b, c, x, y);
        return;
    }
    y.setZero(ndof_);
    for (size_t k = 0; k < patches_.size(); ++k) {
        const AssembledOperator* ops[6];
        double coeffs[6];
        const int n = global_terms(assembled_[k], a, b, c, extrapolate, ops, coeffs);
        for (int i = 0; i < n; ++i) ops[i]->apply(x, y, patches_[k].offset, coeffs[i]);
    }
}

void Physics::combine(double a, double b, double c, bool extrapolate) {
    require(have_now_, "simulation: matrices used before they were formed");
    kron_abc_ = {a, b, c};
    if (kron_) return;
    for (Assembled& g : assembled_) {
        const AssembledOperator* ops[6];
        double coeffs[6];
        const int n = global_terms(g, a, b, c, extrapolate, ops, coeffs);
        g.combined.combine(ops, coeffs, n);
    }
}

void Physics::apply_combined(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
    if (kron_) {  // overwrites y
        kron_->apply(kron_abc_[0], kron_abc_[1], kron_abc_[2], x, y);
        return;
    }
    y.setZero(ndof_);
    for (size_t k = 0; k < patches_.size(); ++k) assembled_[k].combined.apply(x, y, patches_[k].offset);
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
    for (size_t k = 0; k < patches_.size(); ++k)
        for (int i = 0; i < patches_[k].model.ncp(); ++i)
            blocks[size_t(patches_[k].offset / 4 + i)] = assembled_[k].combined.point_block(i);
    return blocks;
}

Eigen::VectorXd Physics::combined_diagonal() const {
    if (kron_) return kron_->diagonal(kron_abc_[0], kron_abc_[1], kron_abc_[2]);
    Eigen::VectorXd d = Eigen::VectorXd::Zero(ndof_);
    for (size_t k = 0; k < patches_.size(); ++k) assembled_[k].combined.add_diagonal(d, patches_[k].offset);
    return d;
}

SparseMatrix Physics::assemble(double a, double b, double c, bool extrapolate) const {
    require(have_now_, "matrices: formed before use");
    std::vector<Eigen::Triplet<double>> trip;
    if (fused()) {  // no element matrices kept: from the assembled ones
        for (size_t k = 0; k < patches_.size(); ++k) {
            const AssembledOperator* ops[6];
            double coeffs[6];
            const int n = global_terms(assembled_[k], a, b, c, extrapolate, ops, coeffs);
            for (int i = 0; i < n; ++i) ops[i]->triplets(patches_[k].offset, coeffs[i], trip);
        }
        SparseMatrix S(ndof_, ndof_);
        S.setFromTriplets(trip.begin(), trip.end());
        return S;
    }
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
