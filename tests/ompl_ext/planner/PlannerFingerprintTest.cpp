// Fingerprints of CurveBiRRT's results on many iteration-bounded problems: status, node, iteration
// and sample counts, the closest tree distance, every tree edge and every solution segment, hashed
// bit for bit. Bounded by iterations, not time, so a run is deterministic: the printed fingerprints
// of two builds are equal exactly when the planner behaves the same on these problems (a refactoring
// that must not change behaviour compares them). The tests assert reproducibility: the same problem
// and seed give the same fingerprint, and another seed gives another one.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/util/Console.h>

#include "../../support/Fingerprint.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/core/ScenarioIO.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

using namespace lastmile;
namespace ob = ompl::base;

namespace
{
    using test::Fingerprint;

    void addNode(Fingerprint &fp, const PathNode &n)
    {
        for (const double v : {n.pose.x, n.pose.y, n.pose.theta, n.kappa, n.s})
            fp.add(v);
    }

    void addSegments(Fingerprint &fp, const std::vector<CurveSegment> &segs)
    {
        fp.add(static_cast<std::uint64_t>(segs.size()));
        for (const CurveSegment &seg : segs)
        {
            addNode(fp, seg.start);
            for (const double v : {seg.curve.kappa0(), seg.curve.a(), seg.curve.b(), seg.curve.c(), seg.curve.length()})
                fp.add(v);
        }
    }

    /** How a case configures the planner beyond its seed. */
    struct Variant
    {
        std::string name;
        std::string sampling{"gmm"};
        unsigned stallIterations{0};
        double duplicateDistance{0.3};
        double startKappa{0.0};
        bool offGridStart{false};
    };

    struct Outcome
    {
        std::uint64_t hash{0};
        bool solved{false};
        unsigned long iterations{0};
        unsigned long nodes{0};
    };

    /** One solve of at most \e iterations iterations, fingerprinted; then a second one of as many more. */
    Outcome fingerprintRun(Scenario sc, unsigned seed, const Variant &variant, unsigned long iterations)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
        if (variant.offGridStart)
            sc.start.kappa = variant.startKappa;
        const auto ss = makeScenarioSetup(sc);
        const auto planner = std::dynamic_pointer_cast<CurveBiRRT>(ss->getPlanner());
        planner->setSeed(seed);
        planner->setSampling(variant.sampling);
        planner->setMixtureStallIterations(variant.stallIterations);
        planner->setDuplicateDistance(variant.duplicateDistance);
        Fingerprint fp;
        Outcome out;
        for (int round = 0; round < 2; ++round)
        {
            const unsigned long limit = planner->iterationCount() + iterations;
            const ob::PlannerStatus status =
                ss->solve(ob::PlannerTerminationCondition([&] { return planner->iterationCount() >= limit; }));
            out.solved = out.solved || status == ob::PlannerStatus::EXACT_SOLUTION;
            fp.add(static_cast<std::uint64_t>(ob::PlannerStatus::StatusType(status)));
            fp.add(static_cast<std::uint64_t>(planner->iterationCount()));
            fp.add(static_cast<std::uint64_t>(planner->nodeCount()));
            fp.add(static_cast<std::uint64_t>(planner->sampleCount()));
            fp.add(planner->treeDistance());
            addSegments(fp, planner->solutionSegments());
            for (const int tag : {CurveBiRRT::START_TREE_TAG, CurveBiRRT::GOAL_TREE_TAG})
                addSegments(fp, planner->treeEdges(tag));
        }
        out.hash = fp.value();
        out.iterations = planner->iterationCount();
        out.nodes = planner->nodeCount();
        return out;
    }

    void print(const std::string &name, const Outcome &o)
    {
        std::printf("fingerprint %-28s %016llx solved=%d iterations=%lu nodes=%lu\n", name.c_str(),
                    static_cast<unsigned long long>(o.hash), o.solved ? 1 : 0, o.iterations, o.nodes);
    }

    Scenario shipped(const std::string &name)
    {
        return loadScenario(std::string(LASTMILE_SOURCE_DIR) + "/scenarios/" + name + ".json");
    }

    constexpr unsigned long ITERATIONS = 3000;
} // namespace

TEST(PlannerFingerprint, DiskWorldsAreReproducible)
{
    const std::vector<Variant> variants = {
        {"default"}, {"random", "random"}, {"stall", "gmm", 50, 0.0}, {"offgrid", "gmm", 0, 0.3, 0.0371, true}};
    Fingerprint all;
    for (const Variant &v : variants)
    {
        const unsigned worlds = v.name == "default" ? 200 : 40;
        for (unsigned world = 1; world <= worlds; ++world)
        {
            const Outcome o = fingerprintRun(makeDiskWorld(world), world, v, ITERATIONS);
            print("disk" + std::to_string(world) + "/" + v.name, o);
            all.add(o.hash);
            if (world % 20 == 0) // reproducible from a fresh planner of the same seed
            {
                EXPECT_EQ(fingerprintRun(makeDiskWorld(world), world, v, ITERATIONS).hash, o.hash) << world;
            }
        }
    }
    std::printf("fingerprint disk-all %016llx\n", static_cast<unsigned long long>(all.value()));
}

TEST(PlannerFingerprint, ShippedScenariosAreReproducible)
{
    const char *names[] = {"corridor_90",      "disk_world",         "grid_map",      "parking_lot",
                           "dynamic/blocked",  "dynamic/bypass",     "dynamic/cross", "dynamic/follow",
                           "dynamic/overtake", "dynamic/pedestrian", "dynamic/wait"};
    Fingerprint all;
    for (const char *name : names)
    {
        const Scenario sc = shipped(name);
        for (unsigned seed = 1; seed <= 10; ++seed)
        {
            const Outcome o = fingerprintRun(sc, seed, Variant{"default"}, ITERATIONS);
            print(std::string(name) + "/" + std::to_string(seed), o);
            all.add(o.hash);
        }
        EXPECT_EQ(fingerprintRun(sc, 1, Variant{"default"}, ITERATIONS).hash,
                  fingerprintRun(sc, 1, Variant{"default"}, ITERATIONS).hash)
            << name;
    }
    std::printf("fingerprint scenarios-all %016llx\n", static_cast<unsigned long long>(all.value()));
}

// Control: the fingerprint sees the planner's randomness (another seed, another result).
TEST(PlannerFingerprint, AnotherSeedGivesAnotherFingerprint)
{
    const Scenario sc = makeDiskWorld(7);
    EXPECT_NE(fingerprintRun(sc, 1, Variant{"default"}, ITERATIONS).hash,
              fingerprintRun(sc, 2, Variant{"default"}, ITERATIONS).hash);
}
