// SPDX-License-Identifier: GPL-3.0-or-later
// p = G q + q0 (eq. 21) satisfies A p + b = 0 exactly for every q; redundant
// rows are counted and inconsistent ones named.
#include <gtest/gtest.h>

#include <random>

#include "dnurbs/constraints.hpp"
#include "dnurbs/errors.hpp"

using namespace dnurbs;

TEST(Reduction, HoldsForEveryQ) {
    const int N = 40;
    Constraints c;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1, 1);
    std::vector<LinearRow> rows;
    for (int r = 0; r < 12; ++r) {  // chained rows: clusters of several variables
        LinearRow row;
        for (int k = 0; k < 3; ++k) row.entries.emplace_back((3 * r + 5 * k) % N, U(rng));
        row.b = U(rng);
        row.label = c.add_label("row " + std::to_string(r));
        rows.push_back(row);
    }
    Reduction red = c.reduce(N, rows, false);
    EXPECT_EQ(red.redundant, 0);
    EXPECT_EQ(red.G.cols(), N - 12);
    for (int trial = 0; trial < 5; ++trial) {
        Eigen::VectorXd q = Eigen::VectorXd::Random(red.G.cols());
        Eigen::VectorXd p = red.G * q + red.q0;
        for (const LinearRow& row : rows) {
            double s = row.b;
            for (const auto& [col, a] : row.entries) s += a * p[col];
            EXPECT_NEAR(s, 0.0, 1e-12);
        }
    }
}

TEST(Reduction, RedundantCountedInconsistentNamed) {
    Constraints c;
    std::vector<LinearRow> rows(3);
    rows[0].entries = {{2, 1.0}};
    rows[0].b = -1.0;
    rows[0].label = c.add_label("first");
    rows[1].entries = {{2, 2.0}};
    rows[1].b = -2.0;  // the same constraint again
    rows[1].label = c.add_label("same again");
    rows[2] = rows[0];
    Reduction red = c.reduce(5, {rows[0], rows[1]}, false);
    EXPECT_EQ(red.redundant, 1);
    rows[2].b = -3.0;
    rows[2].label = c.add_label("contradiction");
    try {
        c.reduce(5, rows, false);
        FAIL() << "no error for inconsistent constraints";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("contradiction"), std::string::npos);
    }
    Reduction ls = c.reduce(5, rows, true);
    EXPECT_GT(ls.residual, 0.1);
}
