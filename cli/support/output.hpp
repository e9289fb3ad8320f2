// dualpeg CLI — every file the command writes, in one place (input files are
// read by dualpeg/io/files.hpp: read_file, capped).
//
// Outputs. A destination is checked before anything is computed
// (OutputPlan::check), so a bad path gives an early, clear error and no work
// is wasted; then the result is written with write_output / OutputFile:
//   "-", /dev/stdout, /dev/stderr, the stream it names, written where it stands (an
//   /dev/fd/N, /proc/self/fd/N   appended file keeps its content, a pipe works);
//                                write errors on standard output are reported
//                                as "cannot write standard output: ...";
//   a regular file or a new name a temporary in the same directory, fsync'ed
//                                and renamed over the target: a reader never
//                                sees half a file, and an error leaves the old
//                                file as it was. A replaced file keeps its mode;
//   a symbolic link              its (final) target is written as above; the
//                                link stays a link — when the user named it.
//                                A name the command derives (Naming::Derived:
//                                FILE-depth.svg beside FILE.svg, the files of a
//                                --report folder) is never followed: a link, or
//                                anything but a regular file, there is refused;
//   a character device or FIFO   written directly, never replaced (as root too);
//   a directory, block device,   refused.
//   socket
// An output that is the same file as one of the run's inputs (device and
// inode, after links; standard input and an appended standard output
// included) is refused: writing it would destroy the input.
// Every failure to write is an InputError naming the path and the reason
// (exit status 2): the destination the caller chose cannot take the output.
//
// Typical use, in a subcommand's callback:
//   OutputPlan plan;
//   plan.add_input("--geometry", o.geometry.file);
//   plan.add("--json", o.json);
//   plan.add_plot("--svg", o.svg, PlotFormat::Svg);
//   plan.check();                       // throws InputError before any work
//   ... compute ...
//   write_output(o.json, text);
//
// Temporaries (and a running gnuplot) are registered with the signal guard:
// SIGINT, SIGTERM and SIGHUP remove them and stop the child before the process
// dies of the signal (install_signal_guard, called once by main).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <sys/types.h>
#include <vector>

namespace dualpeg::cli {

// The image formats a plot option writes; the file name must end in the
// format's extension (".svg", ".png", ".pdf"), or be "-" for stdout, or an
// existing character device or FIFO.
enum class PlotFormat { Svg, Png, Pdf };
std::string_view plot_extension(PlotFormat f);

// Who chose a destination's name. A name the user gave may be a symbolic link
// (it is followed); a name the command made up from it (sibling_path, a file
// in a --report folder) is not followed: the user never saw it, so a link (or
// a FIFO, a device) planted there is refused rather than written through.
enum class Naming { User, Derived };

// True when path names the standard output: "-", /dev/stdout, /dev/fd/1,
// /proc/self/fd/1, or a link to one of them.
bool is_standard_output(const std::string& path);

// A text shown on a terminal or in a text report, with every control
// character but the line break and the tab escaped as echo does (\x1b): no
// escape sequence from a user's file reaches a terminal.
std::string printable_text(std::string_view text);

// The outputs one run will write, checked together before the work starts.
class OutputPlan {
 public:
  // Adds the destination of `option`; an empty path means "not requested".
  void add(std::string option, std::string path, Naming naming = Naming::User);
  // Adds a plot destination whose extension must match the format.
  void add_plot(std::string option, std::string path, PlotFormat format,
                Naming naming = Naming::User);
  // Adds the figures of an option that draws several: the first at `path`, one
  // more at sibling_path(path, s) for each suffix s (Naming::Derived). A
  // stream, a device or a FIFO cannot take several images: InputError naming
  // the option.
  void add_plot_set(const std::string& option, const std::string& path, PlotFormat format,
                    const std::vector<std::string>& suffixes);
  // Adds a file the run reads ("-" = standard input; empty = none): no output
  // may be the same file.
  void add_input(std::string option, std::string path);
  // Throws InputError when a destination cannot be written (missing or
  // unwritable directory, a directory, a block device or socket, a derived
  // name that is a link), when a plot file name does not match its format,
  // when two options write to the same place (both standard output, or one
  // file under two names), or when an output is one of the inputs.
  void check() const;

 private:
  struct Entry {
    std::string option, path;
    Naming naming;
  };
  std::vector<Entry> entries_, inputs_;
};

// The path of a further figure beside `path`: "a/b.svg" + "-depth" gives
// "a/b-depth.svg" (a dot in a directory name is not an extension).
std::string sibling_path(const std::string& path, std::string_view suffix);

// Checks one destination as OutputPlan::check does (throws InputError).
void check_output_path(const std::string& path, const std::string& option,
                       Naming naming = Naming::User);

// An output being written: open, write any number of times, commit. A
// regular-file destination becomes visible only at commit(); destroying an
// uncommitted OutputFile removes its temporary.
class OutputFile {
 public:
  explicit OutputFile(const std::string& path, Naming naming = Naming::User);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // Buffers text; writes out when the buffer is full. Throws InputError.
  void write(std::string_view text);
  // Writes the buffer out now (a stream consumer wants to see rows as they come).
  void flush();
  // Flushes, fsyncs and renames into place. Throws InputError.
  void commit();

 private:
  void write_all(const char* data, std::size_t size);
  [[noreturn]] void fail(int error_number);

  std::string path_;    // as the user wrote it (for messages)
  std::string target_;  // where the bytes end up (symlinks resolved)
  std::string temp_;    // the temporary, for a regular-file target
  int fd_ = -1;
  int slot_ = -1;  // signal-guard registration of temp_
  bool is_stream_ = false;  // fd_ is the caller's (standard output, /dev/fd/N): never closed
  bool committed_ = false;
  mode_t mode_ = 0;
  std::string buffer_;
};

// Writes text to path ("-" = stdout) as described above; throws InputError.
void write_output(const std::string& path, const std::string& text, Naming naming = Naming::User);

// Makes sure dir is a directory the command can write files into (creating
// it, and only it, when missing: its parent must exist). Throws InputError
// naming `option` and the reason otherwise.
void prepare_output_directory(const std::string& dir, const std::string& option);

// --- process-wide guards (main.cpp) ----------------------------------------

// Ignores SIGPIPE (a closed pipe becomes an EPIPE write error), installs the
// SIGINT/SIGTERM/SIGHUP cleanup and makes sure descriptors 0, 1, 2 are open
// (a closed one is taken by /dev/null, or /dev/full for stdout, so no file the
// command opens can land on it; output to a closed stdout is then reported).
void install_signal_guard();
// Registers a path (file or empty directory) for removal on a fatal signal;
// returns the slot for unregister_temporary (-1 when the table is full).
int register_temporary(const std::string& path);
void unregister_temporary(int slot);
// The child process to kill (and reap) on a fatal signal; 0 for none.
void register_child(pid_t pid);

// Flushes std::cout and stdout; throws InputError "cannot write standard
// output: ..." when anything written to them was lost.
void finish_standard_output();

}  // namespace dualpeg::cli
