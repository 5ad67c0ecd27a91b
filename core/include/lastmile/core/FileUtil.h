#pragma once

#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace lastmile
{
    /** \brief An output file or folder that cannot be written; the message names the option, the path and
     * the operating system's reason. */
    class OutputError : public std::runtime_error
    {
    public:
        using std::runtime_error::runtime_error;
    };

    /**
     * \brief The output files of one job, checked before the job and replaced together after it.
     *
     * add() checks that a file can be written (its folder exists and takes a new file, the name is not too
     * long, it is not a directory) by creating its temporary file, a short random name in the same folder:
     * a job fails before its work when an output cannot be written. write() fills the temporary file;
     * commit() renames every written one onto its path. Until commit() succeeds every existing file is as it
     * was; when one rename fails the files already renamed are put back, so that either every written
     * file is the new one or every existing file is the old one. Files and folders the set created are
     * removed again when it is destroyed uncommitted; it never removes a file it did not create.
     */
    class OutputSet
    {
    public:
        OutputSet() = default;
        ~OutputSet();
        OutputSet(const OutputSet &) = delete;
        OutputSet &operator=(const OutputSet &) = delete;

        /**
         * \brief Reserve \e path, the value of command-line option \e option ("--out"), and create its
         * temporary file. \throws OutputError "--out: cannot write 'PATH': REASON"
         */
        void add(const std::string &path, const std::string &option);

        /**
         * \brief Make sure folder \e dir exists (creating it and missing parents, removed again unless
         * committed). \throws OutputError "--out: cannot create folder 'DIR': REASON"
         */
        void addFolder(const std::string &dir, const std::string &option);

        /** \brief Write \e content into the temporary file of \e path (added before). \throws OutputError */
        void write(const std::string &path, const std::string &content);

        /**
         * \brief Rename every written temporary file onto its path, all or none; the temporaries of files
         * never written are removed. \throws OutputError naming the file that could not be replaced
         */
        void commit();

    private:
        struct Entry
        {
            std::string path, option, temporary;
            bool written{false};
        };
        Entry &entry(const std::string &path);
        void discard() noexcept;

        std::vector<Entry> entries_;
        std::unordered_map<std::string, std::size_t> index_; ///< entry of each path, as given and canonical
        std::vector<std::string> createdFolders_;            ///< in creation order, parents first
        bool committed_{false};
    };

    /**
     * \brief Write \e content to \e path via a temporary file in the same folder and a rename, so that
     * readers never see a half-written file and a failure leaves no file behind.
     * \throws OutputError naming the path and the reason
     */
    void writeFileAtomically(const std::string &path, const std::string &content);

    /** \brief The whole file as a string. \throws std::runtime_error naming the path */
    std::string readFile(const std::string &path);

    /** \brief Shortest decimal text that parses back to exactly \e value ("%.17g" fallback). */
    std::string formatRoundTrip(double value);
} // namespace lastmile
