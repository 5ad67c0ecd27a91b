#include "lastmile/timing/ObstaclePrediction.h"

namespace lastmile::timing
{
    void ObstaclePrediction::coveringCircles(std::vector<double> &offsets, double &radius) const
    {
        const ObstacleShape &s = shape();
        if (s.type == ObstacleShape::Type::Disk)
        {
            offsets = {0.0};
            radius = s.radius;
            return;
        }
        // A box is replaced by the circles that cover it: conservative w.r.t. the exact box.
        const CircleFootprint cover(s.length, s.width);
        offsets = cover.offsets();
        radius = cover.radius();
    }
} // namespace lastmile::timing
