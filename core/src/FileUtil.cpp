#include "lastmile/core/FileUtil.h"

#include <cerrno>
#include <charconv>
#include <climits>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace lastmile
{
    namespace
    {
        namespace fs = std::filesystem;

        /** "--out: cannot write 'x.csv': No such file or directory" (no option: from "cannot"). */
        OutputError outputError(const std::string &option, const std::string &what, const std::string &path,
                                const std::string &reason)
        {
            return OutputError((option.empty() ? "" : option + ": ") + what + " '" + path + "': " + reason);
        }

        OutputError outputError(const std::string &option, const std::string &what, const std::string &path, int err)
        {
            return outputError(option, what, path, std::string(std::strerror(err)));
        }

        /** The folder \e path is in, as a prefix for names in it: "" for the current folder. */
        std::string folderPrefix(const std::string &path)
        {
            const fs::path parent = fs::path(path).parent_path();
            return parent.empty() ? std::string() : (parent / "").string();
        }

        /** A short random name in \e prefix's folder, e.g. "out/.lastmile-k3f9x0qa": far below NAME_MAX. */
        std::string randomName(const std::string &prefix)
        {
            static const char ALPHABET[] = "0123456789abcdefghijklmnopqrstuvwxyz";
            thread_local std::mt19937_64 random(std::random_device{}() ^ static_cast<std::uint64_t>(::getpid()));
            std::string name = prefix + ".lastmile-";
            for (int i = 0; i < 8; ++i)
                name += ALPHABET[random() % (sizeof ALPHABET - 1)];
            return name;
        }

        /** Create a new empty file of a random name beside \e path; its name, or -1 in \e err. */
        std::string createTemporaryBeside(const std::string &path, int &err)
        {
            for (int attempt = 0; attempt < 100; ++attempt)
            {
                const std::string name = randomName(folderPrefix(path));
                const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
                if (fd >= 0)
                {
                    ::close(fd);
                    return name;
                }
                if (errno != EEXIST)
                {
                    err = errno;
                    return {};
                }
            }
            err = EEXIST;
            return {};
        }

        /** Why \e path cannot take a new file, or empty. Not over a device or FIFO (a rename would replace the
         * node itself, e.g. /dev/null). */
        std::string fileNameProblem(const std::string &path)
        {
            const fs::path p(path);
            struct stat st;
            const bool exists = ::stat(path.c_str(), &st) == 0;
            if (!p.has_filename() || (exists && S_ISDIR(st.st_mode)))
                return std::strerror(EISDIR);
            if (exists && !S_ISREG(st.st_mode))
                return "not a regular file";
            const std::string folder = folderPrefix(path);
            const long nameMax = ::pathconf(folder.empty() ? "." : folder.c_str(), _PC_NAME_MAX);
            if (p.filename().string().size() > static_cast<std::size_t>(nameMax > 0 ? nameMax : NAME_MAX))
                return std::strerror(ENAMETOOLONG);
            return {};
        }

        /** Write all of \e content to the existing file \e path; 0 or the errno value. */
        int writeAll(const std::string &path, const std::string &content)
        {
            const int fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
            if (fd < 0)
                return errno;
            std::size_t done = 0;
            while (done < content.size())
            {
                const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
                if (n < 0 && errno == EINTR)
                    continue;
                if (n < 0)
                {
                    const int err = errno;
                    ::close(fd);
                    return err;
                }
                done += static_cast<std::size_t>(n);
            }
            return ::close(fd) == 0 ? 0 : errno;
        }

        /** The old file at a path, kept until every new file is in place. */
        struct Backup
        {
            std::string name;  ///< empty: there was no old file
            bool moved{false}; ///< renamed away (no hard links here) rather than linked
        };

        /** Keep the file at \e path (if any) under a random name beside it: a hard link, else a rename. */
        Backup keepOldFile(const std::string &path, int &err)
        {
            Backup b;
            struct stat st;
            if (::lstat(path.c_str(), &st) != 0)
                return b;
            if (S_ISDIR(st.st_mode)) // became a directory since add(): never move it aside
            {
                err = EISDIR;
                return b;
            }
            for (int attempt = 0; attempt < 100; ++attempt)
            {
                const std::string name = randomName(folderPrefix(path));
                if (::link(path.c_str(), name.c_str()) == 0)
                {
                    b.name = name;
                    return b;
                }
                if (errno == EEXIST)
                    continue;
                if (::rename(path.c_str(), name.c_str()) == 0)
                {
                    b.name = name;
                    b.moved = true;
                    return b;
                }
                err = errno;
                return b;
            }
            err = EEXIST;
            return b;
        }

        /** Put \e backup back at \e path, or remove the new file at \e path when there was no old one. */
        void restore(const std::string &path, const Backup &backup)
        {
            if (backup.name.empty())
                ::unlink(path.c_str());
            else
                ::rename(backup.name.c_str(), path.c_str());
        }

        /** Give up \e backup of \e path, whose file was not replaced: a moved old file goes back, a link goes. */
        void dropBackup(const std::string &path, const Backup &backup)
        {
            if (backup.moved)
                restore(path, backup);
            else if (!backup.name.empty())
                ::unlink(backup.name.c_str());
        }
    } // namespace

    OutputSet::~OutputSet()
    {
        if (!committed_)
            discard();
    }

    void OutputSet::discard() noexcept
    {
        for (const Entry &e : entries_)
            ::unlink(e.temporary.c_str());
        for (auto it = createdFolders_.rbegin(); it != createdFolders_.rend(); ++it)
            ::rmdir(it->c_str()); // only when empty: never a file this set did not create
    }

    void OutputSet::addFolder(const std::string &dir, const std::string &option)
    {
        std::vector<fs::path> missing; // deepest first
        std::error_code ec;
        fs::path p = fs::path(dir).lexically_normal();
        if (!p.has_filename())
            p = p.parent_path();
        for (; !p.empty() && !fs::exists(p, ec); p = p.parent_path())
        {
            missing.push_back(p);
            if (p == p.parent_path())
                break;
        }
        for (auto it = missing.rbegin(); it != missing.rend(); ++it)
        {
            if (::mkdir(it->c_str(), 0777) == 0)
                createdFolders_.push_back(it->string());
            else if (errno != EEXIST)
                throw outputError(option, "cannot create folder", dir, errno);
        }
        struct stat st;
        if (::stat(dir.c_str(), &st) != 0)
            throw outputError(option, "cannot create folder", dir, errno);
        if (!S_ISDIR(st.st_mode))
            throw outputError(option, "cannot create folder", dir, ENOTDIR);
    }

    void OutputSet::add(const std::string &path, const std::string &option)
    {
        std::error_code ec;
        const std::string key = fs::weakly_canonical(fs::absolute(path, ec), ec).string();
        for (const std::string &k : {path, key})
            if (const auto it = index_.find(k); it != index_.end())
                throw OutputError(option + ": '" + path + "' is also the file of " + entries_[it->second].option);
        if (const std::string why = fileNameProblem(path); !why.empty())
            throw outputError(option, "cannot write", path, why);
        int err = 0;
        const std::string temporary = createTemporaryBeside(path, err);
        if (temporary.empty())
            throw outputError(option, "cannot write", path, err);
        index_.emplace(path, entries_.size());
        if (!ec)
            index_.emplace(key, entries_.size());
        entries_.push_back({path, option, temporary, false});
    }

    OutputSet::Entry &OutputSet::entry(const std::string &path)
    {
        const auto it = index_.find(path);
        if (it == index_.end())
            throw std::logic_error("OutputSet: '" + path + "' was not added");
        return entries_[it->second];
    }

    void OutputSet::write(const std::string &path, const std::string &content)
    {
        Entry &e = entry(path);
        if (const int err = writeAll(e.temporary, content))
            throw outputError(e.option, "cannot write", path, err);
        e.written = true;
    }

    void OutputSet::commit()
    {
        std::vector<const Entry *> written;
        for (const Entry &e : entries_)
            if (e.written)
                written.push_back(&e);
        // One rename replaces one file atomically; with more, the old files are kept until all are in place.
        std::vector<Backup> backups(written.size());
        if (written.size() > 1)
            for (std::size_t i = 0; i < written.size(); ++i)
            {
                int err = 0;
                backups[i] = keepOldFile(written[i]->path, err);
                if (err != 0)
                {
                    for (std::size_t j = 0; j < i; ++j)
                        dropBackup(written[j]->path, backups[j]);
                    throw outputError(written[i]->option, "cannot replace", written[i]->path, err);
                }
            }
        for (std::size_t i = 0; i < written.size(); ++i)
        {
            if (::rename(written[i]->temporary.c_str(), written[i]->path.c_str()) == 0)
                continue;
            const int err = errno;
            for (std::size_t j = 0; j < i; ++j)
                restore(written[j]->path, backups[j]);
            for (std::size_t j = i; j < written.size(); ++j)
                dropBackup(written[j]->path, backups[j]);
            throw outputError(written[i]->option, "cannot write", written[i]->path, err);
        }
        for (const Backup &b : backups)
            if (!b.name.empty())
                ::unlink(b.name.c_str());
        committed_ = true;
        for (const Entry &e : entries_)
            if (!e.written)
                ::unlink(e.temporary.c_str());
        for (auto it = createdFolders_.rbegin(); it != createdFolders_.rend(); ++it)
            ::rmdir(it->c_str()); // a created folder nothing was written to goes again
    }

    void writeFileAtomically(const std::string &path, const std::string &content)
    {
        OutputSet output;
        output.add(path, "");
        output.write(path, content);
        output.commit();
    }

    std::string readFile(const std::string &path)
    {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throw std::runtime_error("cannot read '" + path + "': it is a directory");
        std::ifstream in(path, std::ios::binary);
        if (!in)
            throw std::runtime_error("cannot read '" + path + "': no such file or not readable");
        std::ostringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }

    std::string formatRoundTrip(double value)
    {
        char buf[64];
        const auto res = std::to_chars(buf, buf + sizeof(buf), value);
        if (res.ec == std::errc())
            return std::string(buf, res.ptr);
        std::snprintf(buf, sizeof(buf), "%.17g", value);
        return buf;
    }
} // namespace lastmile
