#include "lastmile/core/PgmImage.h"

#include <cctype>
#include <stdexcept>

#include "lastmile/core/InputLimits.h"

namespace lastmile
{
    namespace
    {
        /** Reads the whitespace-separated decimal tokens of a PGM header (and of a P2 body). */
        class PgmTokenizer
        {
        public:
            explicit PgmTokenizer(const std::string &bytes) : s_(bytes) {}

            /** Skip whitespace and '#' comments (a comment runs to the end of its line). */
            void skipSpace()
            {
                while (pos_ < s_.size())
                {
                    const unsigned char c = static_cast<unsigned char>(s_[pos_]);
                    if (c == '#')
                        while (pos_ < s_.size() && s_[pos_] != '\n' && s_[pos_] != '\r')
                            ++pos_;
                    else if (std::isspace(c))
                        ++pos_;
                    else
                        break;
                }
            }

            /** A non-negative decimal integer no larger than \e limit. */
            long long number(const char *what, long long limit)
            {
                skipSpace();
                if (pos_ >= s_.size())
                    throw std::runtime_error(std::string("truncated PGM: missing ") + what);
                if (!std::isdigit(static_cast<unsigned char>(s_[pos_])))
                    throw std::runtime_error(std::string("bad PGM: ") + what + " is not a non-negative integer");
                long long v = 0;
                while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_])))
                {
                    v = v * 10 + (s_[pos_++] - '0');
                    if (v > limit)
                        throw std::runtime_error(std::string("bad PGM: ") + what + " is larger than " +
                                                 std::to_string(limit));
                }
                if (pos_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[pos_])) && s_[pos_] != '#')
                    throw std::runtime_error(std::string("bad PGM: ") + what + " is not a non-negative integer");
                return v;
            }

            std::size_t pos() const { return pos_; }
            void advance() { ++pos_; }

        private:
            const std::string &s_;
            std::size_t pos_{0};
        };
    } // namespace

    PgmImage parsePgm(const std::string &bytes)
    {
        if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2'))
            throw std::runtime_error("not a PGM image (the file must start with \"P5\" or \"P2\")");
        const bool binary = bytes[1] == '5';
        PgmTokenizer tok(bytes);
        tok.advance();
        tok.advance();
        PgmImage img;
        img.width = static_cast<int>(tok.number("width", PGM_MAX_PIXELS));
        img.height = static_cast<int>(tok.number("height", PGM_MAX_PIXELS));
        img.maxval = static_cast<int>(tok.number("maxval", 65535));
        if (img.width == 0 || img.height == 0)
            throw std::runtime_error("bad PGM: width and height must be positive");
        if (img.maxval == 0)
            throw std::runtime_error("bad PGM: maxval must be between 1 and 65535");
        const long long count = static_cast<long long>(img.width) * img.height;
        if (count > PGM_MAX_PIXELS)
            throw std::runtime_error("bad PGM: more than " + std::to_string(PGM_MAX_PIXELS) + " pixels");
        img.pixels.resize(static_cast<std::size_t>(count));
        if (binary)
        {
            // Exactly one whitespace byte separates maxval from the raster.
            std::size_t p = tok.pos();
            if (p >= bytes.size() || !std::isspace(static_cast<unsigned char>(bytes[p])))
                throw std::runtime_error("truncated PGM: no raster after the header");
            ++p;
            const std::size_t bpp = img.maxval > 255 ? 2 : 1;
            if (bytes.size() - p < static_cast<std::size_t>(count) * bpp)
                throw std::runtime_error("truncated PGM: raster holds " + std::to_string(bytes.size() - p) +
                                         " bytes, expected " + std::to_string(static_cast<std::size_t>(count) * bpp));
            for (std::size_t i = 0; i < img.pixels.size(); ++i)
            {
                unsigned v = static_cast<unsigned char>(bytes[p + i * bpp]);
                if (bpp == 2)
                    v = (v << 8) | static_cast<unsigned char>(bytes[p + i * bpp + 1]); // big-endian
                if (v > static_cast<unsigned>(img.maxval))
                    throw std::runtime_error("bad PGM: pixel " + std::to_string(i) + " is larger than maxval");
                img.pixels[i] = static_cast<std::uint16_t>(v);
            }
        }
        else
        {
            for (std::size_t i = 0; i < img.pixels.size(); ++i)
                img.pixels[i] = static_cast<std::uint16_t>(tok.number("pixel value", img.maxval));
        }
        return img;
    }

    PgmImage readPgm(const std::string &path)
    {
        const std::string bytes = readInputFile(path, MAX_PGM_FILE_BYTES, "PGM image");
        try
        {
            return parsePgm(bytes);
        }
        catch (const std::runtime_error &e)
        {
            throw std::runtime_error("'" + path + "': " + e.what());
        }
    }

    std::string formatPgm(const PgmImage &image, bool binary)
    {
        std::string out = std::string(binary ? "P5" : "P2") + "\n" + std::to_string(image.width) + " " +
                          std::to_string(image.height) + "\n" + std::to_string(image.maxval) + "\n";
        for (std::size_t i = 0; i < image.pixels.size(); ++i)
        {
            const std::uint16_t v = image.pixels[i];
            if (!binary)
                out += std::to_string(v) + ((i + 1) % static_cast<std::size_t>(image.width) == 0 ? "\n" : " ");
            else if (image.maxval > 255)
            {
                out += static_cast<char>(v >> 8);
                out += static_cast<char>(v & 0xff);
            }
            else
                out += static_cast<char>(v);
        }
        return out;
    }
} // namespace lastmile
