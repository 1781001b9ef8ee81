#pragma once
// A recording as the reader tools see it: one bag file, or the numbered files of a split
// recording (`<stem>_0000<ext>`, `<stem>_0001<ext>`, ... as SplitWriter writes them) read as one.
//
//   Recording r("run.db3");          // run.db3 itself, or run_0000.db3, run_0001.db3, ...
//   Recording r("run_0000.db3");     // that file and every later one of its set
//   Recording r("recordings/");      // the one numbered set in the directory
//   r.for_each({}, [](const TopicRecord& t, const MessageOut& m) { ...; return true; });
//
// Topics are merged over the files by (name, pad): their counts are sums, their time spans the
// union, and `TopicRecord::id` is the recording's own id (1, 2, ... in order of appearance), not a
// file's. Messages come file by file in numbering order, each file in arrival order. A number
// missing between the first and the last file of the set is a gap in the set: `missing_files()`
// names it (the reader tools print it), the files around it are read.

#include <filesystem>
#include <map>
#include <memory>
#include <mmeloc/recorder/bag.hpp>
#include <string>
#include <vector>

namespace mmeloc::recorder {

/// The files of one recording, found from what the user gave.
struct RecordingFiles {
  std::vector<std::filesystem::path> files;          ///< in numbering order
  std::vector<std::filesystem::path> missing_files;  ///< numbers absent between the first and last
  bool split = false;      ///< a numbered set (even of one file)
  int first_index = 0;     ///< number of files.front() (split only)
};

/// Resolves `given` to the files of one recording. A regular file that is not numbered is that
/// file alone; a numbered file (`<stem>_NNNN<ext>`) is that file and the later files of its set; a
/// directory is the one numbered set it holds; a path that does not exist is the base name of a
/// set (`run.db3` for `run_0000.db3`, ...). Throws BagFormatError naming `given` and what was
/// looked for when nothing matches, or when a directory holds several sets.
RecordingFiles find_recording_files(const std::filesystem::path& given);

/// Reads one recording (one or several files) without modifying it.
class Recording {
 public:
  /// Opens (and with `check`, quick-checks) every file before anything is read. Throws
  /// BagFormatError naming the file at fault.
  explicit Recording(const std::filesystem::path& given, bool check = true);
  ~Recording();
  Recording(const Recording&) = delete;
  Recording& operator=(const Recording&) = delete;

  const RecordingFiles& files() const { return files_; }
  /// Meta of the first file (file_index is the first file's).
  std::map<std::string, std::string> meta() const;
  /// Every topic, merged over the files, in order of first appearance.
  const std::vector<TopicRecord>& topics() const { return topics_; }
  /// Every gap row of every file, topic_id mapped to the recording's topic ids.
  std::vector<GapRecord> gaps() const;
  /// Messages passing `filter`, file after file, in arrival order; `fn` returns false to stop.
  void for_each(const ReadFilter& filter,
                const std::function<bool(const TopicRecord&, const MessageOut&)>& fn) const;
  /// "ok" when every file passes SQLite's integrity check, else the reports by file.
  std::string integrity_check() const;
  /// One line per file read and per missing file, for the tools' output.
  std::string describe() const;

 private:
  RecordingFiles files_;
  std::vector<std::unique_ptr<BagReader>> bags_;
  std::vector<TopicRecord> topics_;
  /// Per file: file topic id -> index into topics_.
  std::vector<std::map<std::int64_t, std::size_t>> topic_index_;
};

}  // namespace mmeloc::recorder
