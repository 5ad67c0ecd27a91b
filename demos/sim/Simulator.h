#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "lastmile/core/Pose2.h"
#include "lastmile/core/Scenario.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/replanning/CycleReport.h"
#include "lastmile/replanning/ReplanningConfig.h"
#include "lastmile/replanning/ReplanningLoop.h"

namespace lastmile::sim
{
    /**
     * \brief A simulated closed loop's settings: the replanning loop's (occlusion also makes the static
     * obstacles block the simulated sensor's view), the simulation step and the sensor's error model.
     */
    struct SimulationConfig : replanning::ReplanningConfig
    {
        /** Simulation step, s: the car and the obstacles move and collisions are judged every step
            (at most 10 ms). Must divide the cycle. */
        double simulationStep{0.01};
        /** Probability that the simulated sensor misses an obstacle in a scan (robustness runs). */
        double missProbability{0.0};
        /** Multiplies the scenario's sensing.position_noise_std, for the sensor and the tracker alike
            (robustness runs). */
        double noiseScale{1.0};
        /** The loop's path planner. CurveBiRRT within the counted workBudget() by default, so that a
            run replays bit for bit on any host and in any build (the clock budget of a robot, the
            default of ReplanningLoop, would give a slower host fewer iterations). */
        replanning::PathPlanner planner{replanning::curveBiRRTPlanner(replanning::workBudget())};

        /** \brief Empty when every value is usable, else the reason naming the field. */
        std::string validate() const;

        /** \brief The loop's settings for \e scenario: the tracker's measurement noise is the sensor's. */
        replanning::ReplanningConfig loopConfig(const Scenario &scenario) const;
    };

    /** \brief The true pose of one moving obstacle at one simulation step (a row of obstacles.csv). */
    struct ObstacleRow
    {
        double t{0.0};
        std::string id;
        Pose2 pose;
    };

    /** \brief Highest sensing.rate_hz the simulator takes: one scan per millisecond (the format allows any > 0). */
    constexpr double MAX_SENSING_RATE_HZ = 1000.0;
    /**
     * \brief Longest time_limit the simulator takes (the format allows any > 0): one hour, 360 000 steps of
     * 10 ms, about 25 MB of trace (1e300 s overflowed the step count and crashed).
     */
    constexpr double MAX_TIME_LIMIT_S = 3600.0;
    /** \brief Highest vehicle.max_speed the simulator takes (its step shrinks with the speed: 0.9 ms at this one). */
    constexpr double MAX_SIMULATED_SPEED = 100.0;
    /** \brief Longest distance the car may drive between two trace rows (docs/formats.md, section 2). */
    constexpr double MAX_ROW_DISTANCE_M = 0.1;

    /**
     * \brief Why the simulator cannot run \e scenario although the format allows it, or empty: a
     * sensing.rate_hz above MAX_SENSING_RATE_HZ (a huge rate ran for ever), a time_limit above
     * MAX_TIME_LIMIT_S (a run is kept in memory step by step; 1e300 s crashed) or a vehicle.max_speed above
     * MAX_SIMULATED_SPEED (the step shrinks with the speed), or a vehicle.max_reverse_speed above 0 (the
     * replanning loop drives forward only). Names the key, e.g. "time_limit: 1e+300 s is above the
     * simulator's 3600 s".
     */
    std::string simulatorLimitProblem(const Scenario &scenario);

    /**
     * \brief The simulation step for \e config and a car of \e maxSpeed: config.simulationStep, or a
     * smaller divisor of config.cycle when the car could drive more than MAX_ROW_DISTANCE_M in one step
     * (above 9 m/s with the default 10 ms: the step keeps 10 % below that distance).
     */
    double simulationStepFor(const SimulationConfig &config, double maxSpeed);

    /** \brief A collision counts as one "while moving" when the car moved within this long before it, s. */
    constexpr double MOVING_WINDOW_S = 1.0;

    /**
     * \brief True when the car of \e trace drove any distance (more than 1 mm, either direction) in
     * [t - window, t]: the arc length \e s of the rows, interpolated at both ends.
     */
    bool movedWithin(const Trajectory &trace, double t, double window);

    /** \brief Everything a closed-loop run produced. */
    struct SimulationResult
    {
        bool planned{false}; ///< a first path was found (and, for a moving start, timed)
        /** Why not: ReplanningLoop::initialFailure(); the car then brakes along its start curvature. */
        std::string initialFailure;
        bool reachedGoal{false};
        bool collided{false};
        bool stopped{false}; ///< standing still at the end
        /** The car moved within MOVING_WINDOW_S before the collision (false without a collision): it
            drove into it; otherwise it was hit standing. */
        bool collidedWhileMoving{false};
        double collisionTime{-1.0};
        double totalTime{0.0}; ///< s, until the goal was reached, a collision or the time limit
        /** s, the obstacle-free minimum time along the first path: each stretch of one direction driven
            (the first from the start speed) to rest at its direction's limit and max_accel
            (timing::minimumTraversalTime), plus the timing's dwell at each cusp; NaN without one. */
        double obstacleFreeTime{std::numeric_limits<double>::quiet_NaN()};
        double pathLength{0.0};   ///< m driven
        double minClearance{0.0}; ///< m, to moving and static obstacles (exact footprints)
        double minClearanceMoving{0.0};
        double minClearanceStatic{0.0};
        int replans{0};
        double planningMsMax{0.0}; ///< the slowest cycle
        double planningMsP99{0.0};
        double initialPlanningMs{0.0};
        /** s, the cycles in which the car stood throughout (at rest at the cycle and not moved by the next). */
        double standingTime{0.0};
        /** s, the loop's CPU time in those cycles: the cycles' own and that of the replans launched in
            them (collected before the end of the run), measured on this host. */
        double standingCpuSeconds{0.0};
        /** s, the planning budgets of the replans launched in those cycles (deterministic: CPU time on a
            robot, counted work in simulation). */
        double standingBudgetSeconds{0.0};
        std::uint64_t seed{0};
        Trajectory trace;                   ///< the car as driven, every simulation step
        std::vector<ObstacleRow> obstacles; ///< every step
        std::vector<replanning::CycleReport> cycles;
        std::vector<std::vector<CurveSegment>> paths;

        /** \brief A first path, yet neither the goal nor a collision by the time limit: the car froze. */
        bool frozen() const { return planned && !reachedGoal && !collided; }
        /** \brief standingCpuSeconds / standingTime: the share of a core the loop takes while standing (NaN
            when it never stood). */
        double standingCpuShare() const
        {
            return standingTime > 0.0 ? standingCpuSeconds / standingTime : std::numeric_limits<double>::quiet_NaN();
        }
        /** \brief standingBudgetSeconds / standingTime (NaN when it never stood). */
        double standingBudgetShare() const
        {
            return standingTime > 0.0 ? standingBudgetSeconds / standingTime : std::numeric_limits<double>::quiet_NaN();
        }
        /** \brief totalTime / obstacleFreeTime for a run that reached the goal, else NaN. */
        double timeToGoalRatio() const
        {
            return reachedGoal ? totalTime / obstacleFreeTime : std::numeric_limits<double>::quiet_NaN();
        }
    };

    /**
     * \brief Drives the scenario in closed loop: the car executes the loop's trajectory exactly, the
     * moving obstacles follow their scripts, the sensor (Detector, occluded by the static obstacles)
     * reports noisy detections at sensing.rate_hz from \e seed, and every simulation step (simulationStepFor()) judges
     * collision of the exact car rectangle against the exact obstacle boxes/disks and the static
     * obstacles. Ends at the goal (within its tolerances, standing), at a collision or at time_limit;
     * without a first path, once the car stands (it brakes at max_accel along its start curvature).
     */
    /**
     * \throws std::invalid_argument for a bad config or a scenario beyond the simulator's limits
     * (simulatorLimitProblem())
     */
    SimulationResult simulate(const Scenario &scenario, const SimulationConfig &config, std::uint64_t seed);

    /**
     * \brief Adds up \e res's standingTime, standingCpuSeconds and standingBudgetSeconds from its cycles
     * and trace: cycle k (at trace row cycleRows[k]) stood when the car was at rest at it and at the next
     * cycle's row (the last row after the last cycle) and drove no distance between.
     */
    void accountStanding(const std::vector<std::size_t> &cycleRows, SimulationResult &res);
} // namespace lastmile::sim
