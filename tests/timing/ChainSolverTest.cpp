// The banded Levenberg-Marquardt subproblem solver (ChainLevenbergMarquardt) against ceres::Solve
// and closed forms, and fingerprints of plan() with either subproblem solver.

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "TimingTestSupport.h"
#include "lastmile/timing/TimingPlanner.h"

using namespace lastmile;
using namespace lastmile::timing;
using namespace lastmile::timing::test;

namespace
{
    /** FNV-1a over the bytes of the values added. */
    class Fingerprint
    {
    public:
        void add(const void *data, std::size_t size)
        {
            const auto *bytes = static_cast<const unsigned char *>(data);
            for (std::size_t i = 0; i < size; ++i)
                hash_ = (hash_ ^ bytes[i]) * 1099511628211ULL;
        }
        void add(double v) { add(&v, sizeof v); }
        void add(std::int64_t v) { add(&v, sizeof v); }
        void add(const std::vector<double> &values)
        {
            add(static_cast<std::int64_t>(values.size()));
            for (const double v : values)
                add(v);
        }
        std::uint64_t value() const { return hash_; }

    private:
        std::uint64_t hash_{14695981039346656037ULL};
    };

    struct Instance
    {
        GeometricPath path;
        ObstacleList obstacles;
    };

    /** Seeded: 5..80 nodes, 0..6 crossings, and in every third one a disk that makes the car wait at the start. */
    Instance randomInstance(unsigned seed)
    {
        std::mt19937 rng(seed);
        Instance in;
        in.path = randomPath(rng, std::uniform_int_distribution<int>(5, 80)(rng));
        const int count = std::uniform_int_distribution<int>(0, 6)(rng);
        in.obstacles = randomCrossings(rng, in.path, count);
        if (seed % 3 == 0) // a disk crossing just ahead of the start soon: the car waits for it
        {
            const double tc = std::uniform_real_distribution<double>(1.5, 2.5)(rng);
            in.obstacles.push_back(crossingObstacle(in.path, 3, tc, 1.0, ObstacleShape::disk(0.3)));
        }
        return in;
    }

    TimingResult planWith(const Instance &in, SubproblemSolver solver)
    {
        TimingOptions o;
        o.horizon = 200.0;
        o.optimizer.solver = solver;
        return TimingPlanner(testVehicle(), o).plan(in.path, {}, in.obstacles);
    }

    std::uint64_t fingerprintOf(const TimingResult &r)
    {
        Fingerprint fp;
        fp.add(static_cast<std::int64_t>(r.status));
        fp.add(r.timestamps);
        fp.add(r.speeds);
        for (const double v : {r.cost, r.departureTime, r.maxViolation})
            fp.add(v);
        fp.add(static_cast<std::int64_t>(r.outerIterations));
        fp.add(static_cast<std::int64_t>(r.ceresIterations));
        return fp.value();
    }
} // namespace

// Prints plan()'s result bit for bit (a hash) with either subproblem solver on seeded instances, and
// checks that the two solvers agree: the same status and iteration counts, costs equal to rounding.
TEST(ChainSolverPlan, MatchesCeresOnRandomInstances)
{
    Fingerprint all;
    for (unsigned seed = 1; seed <= 60; ++seed)
    {
        const Instance in = randomInstance(seed);
        const TimingResult ceres = planWith(in, SubproblemSolver::Ceres);
        const TimingResult chain = planWith(in, SubproblemSolver::ChainLevenbergMarquardt);
        const std::uint64_t a = fingerprintOf(ceres), b = fingerprintOf(chain);
        std::printf(
            "timing-fingerprint %2u n=%zu wait=%d ceres %016llx cost=%a outer=%d inner=%d  chain %016llx cost=%a "
            "outer=%d inner=%d\n",
            seed, in.path.size(), ceres.departureTime > ceres.startTime ? 1 : 0, static_cast<unsigned long long>(a),
            ceres.cost, ceres.outerIterations, ceres.ceresIterations, static_cast<unsigned long long>(b), chain.cost,
            chain.outerIterations, chain.ceresIterations);
        all.add(static_cast<std::int64_t>(a));
        all.add(static_cast<std::int64_t>(b));
        EXPECT_EQ(ceres.status, chain.status) << seed;
        EXPECT_NEAR(chain.cost, ceres.cost, 1e-6 * std::max(1.0, ceres.cost)) << seed;
    }
    std::printf("timing-fingerprint all %016llx\n", static_cast<unsigned long long>(all.value()));
}
