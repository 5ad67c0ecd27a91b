#pragma once

#include <limits>

namespace lastmile
{
    /** \brief Size and motion limits of the ego vehicle (the scenario file's "vehicle" object). */
    struct VehicleParams
    {
        double length{4.0};        ///< along the heading, m
        double width{1.8};         ///< across the heading, m
        double maxCurvature{0.25}; ///< |kappa| limit, 1/m
        /** |dkappa/ds| limit, 1/m^2; infinity when the scenario leaves it out. */
        double maxCurvatureRate{std::numeric_limits<double>::infinity()};
        double maxSpeed{3.0}; ///< m/s
        double maxAccel{1.0}; ///< |longitudinal acceleration| limit, m/s^2
        /** Backward speed limit, m/s; 0 (the default) means the vehicle drives forward only. */
        double maxReverseSpeed{0.0};

        /** \brief The top speed either way, m/s: how far the car can get in a given time. */
        double topSpeed() const { return maxSpeed > maxReverseSpeed ? maxSpeed : maxReverseSpeed; }
    };
} // namespace lastmile
