#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/Core>

namespace lastmile
{
    /** \brief How ROS map_server turns pixel values into occupancy (its "mode" key). */
    enum class RosMapMode
    {
        Trinary, ///< occupied, free, or unknown between the thresholds (ROS's default)
        Scale,   ///< as trinary, but ROS gives the cells between the thresholds a graded occupancy
        Raw,     ///< the pixel value is the occupancy in percent (0-100); larger values are unknown
    };

    /** \brief The contents of a ROS map_server map YAML file (as map_saver writes it). */
    struct RosMapYaml
    {
        std::string image; ///< as written: relative to the YAML file's folder unless absolute
        double resolution{0.05};
        Eigen::Vector2d origin{Eigen::Vector2d::Zero()}; ///< world position of the lower-left pixel corner
        double yaw{0.0};                                 ///< rad, rotation of the map about \e origin
        double occupiedThresh{0.65};
        double freeThresh{0.196};
        bool negate{false};
        RosMapMode mode{RosMapMode::Trinary};
    };

    /** \brief A map YAML that breaks the format: key() names the key ("" for the whole file). */
    class RosMapYamlError : public std::runtime_error
    {
    public:
        RosMapYamlError(std::string key, const std::string &reason);
        const std::string &key() const { return key_; }

    private:
        std::string key_;
    };

    /**
     * \brief Parse the text of a ROS map YAML file: a flat map with the keys image, resolution,
     * origin [x, y, yaw], occupied_thresh, free_thresh, negate (all required, as map_server requires
     * them) and mode (trinary, scale or raw; default trinary). Unknown and repeated keys are errors.
     * \throws RosMapYamlError naming the key and the reason
     */
    RosMapYaml parseRosMapYaml(const std::string &text);
} // namespace lastmile
