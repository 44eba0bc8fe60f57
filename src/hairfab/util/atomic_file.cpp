#include "hairfab/util/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "hairfab/util/error.h"

namespace hairfab {
namespace fs = std::filesystem;
namespace {

std::string last_error() { return std::strerror(errno); }

// The file a write to `target` replaces: a symbolic link is followed, so the
// file it points to gets the new contents and the link stays a link. A
// dangling link is replaced itself.
fs::path resolve_target(const fs::path& target) {
  std::error_code ec;
  if (!fs::is_symlink(fs::symlink_status(target, ec))) return target;
  fs::path real = fs::canonical(target, ec);
  return ec ? target : real;
}

// ".NAME.tmp-XXXXXX.EXT" in target's folder. The leading dot hides it from
// `ls` and from the CLI's --batch folder scans; the repeated extension lets
// encoders that go by the name (OpenCV) pick the right one. Long names are
// cut so that the temporary stays within NAME_MAX.
fs::path temp_name(const fs::path& target, std::mt19937_64& rng) {
  static constexpr char kAlphabet[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  std::string suffix = ".tmp-";
  for (int i = 0; i < 6; ++i) suffix += kAlphabet[rng() % (sizeof kAlphabet - 1)];
  const std::string ext = target.extension().string().substr(0, 16);
  const std::string name = target.filename().string().substr(0, 200);
  return target.parent_path() / ("." + name + suffix + ext);
}

// Creates the temporary with O_EXCL (never an existing file) and mode 0666
// minus the umask, like a plain open() of a new file would; a replaced file's
// permission bits are kept. Returns it open for writing in *fd.
fs::path create_temp_beside(const fs::path& target, const std::string& shown,
                            const struct stat* existing, int* fd) {
  std::mt19937_64 rng(std::random_device{}() ^ (std::uint64_t(::getpid()) << 32));
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path temp = temp_name(target, rng);
    *fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (*fd < 0) {
      if (errno == EEXIST) continue;
      const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
      throw IoError(shown, "cannot create a temporary file in '" + dir.string() +
                               "': " + last_error());
    }
    if (existing) (void)::fchmod(*fd, existing->st_mode & 07777);  // best effort
    return temp;
  }
  throw IoError(shown, "cannot find a free temporary file name beside it");
}

// HAIRFAB_DURABLE_WRITES=1 in the environment: fsync before the rename.
bool durable_from_environment() {
  const char* v = std::getenv("HAIRFAB_DURABLE_WRITES");
  return v != nullptr && std::string_view(v) != "" && std::string_view(v) != "0";
}

std::atomic<bool>& durable_flag() {
  static std::atomic<bool> flag{durable_from_environment()};
  return flag;
}

// Writes all of `bytes` to fd and closes it (also on failure).
void write_all_and_close(int fd, std::string_view bytes, const std::string& shown) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? last_error() : "no progress";
      ::close(fd);
      throw IoError(shown, "write failed after " + std::to_string(done) + " of " +
                               std::to_string(bytes.size()) + " bytes: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  // fsync before the rename when asked, so that after a power loss the new
  // name never points at a file whose data did not reach the disk.
  if (durable_writes() && ::fsync(fd) != 0) {
    const std::string why = last_error();
    ::close(fd);
    throw IoError(shown, "flushing to disk failed: " + why);
  }
  if (::close(fd) != 0) throw IoError(shown, "write failed: " + last_error());
}

// The temporary-and-rename around fill(temp, fd): fill writes the temporary
// (fd is open on it; fill closes it) and throws on failure. `direct(real)`
// writes targets that are not regular files (/dev/null, a FIFO) in place: a
// rename would replace the node itself, and atomicity means nothing there.
template <class Fill, class Direct>
void replace_atomically(const fs::path& target, Fill&& fill, Direct&& direct) {
  const std::string shown = target.string();
  const fs::path real = resolve_target(target);
  const fs::path dir = real.parent_path().empty() ? fs::path(".") : real.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError(shown, "cannot write: the folder '" + dir.string() + "' does not exist");

  struct stat st {};
  const bool exists = ::stat(real.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) throw IoError(shown, "is a folder, expected a file name");
  if (exists && !S_ISREG(st.st_mode)) {
    direct(real);
    return;
  }

  int fd = -1;
  const fs::path temp = create_temp_beside(real, shown, exists ? &st : nullptr, &fd);
  try {
    fill(temp, fd);
    if (::rename(temp.c_str(), real.c_str()) != 0)
      throw IoError(shown, "cannot rename the temporary file into place: " + last_error());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
}

}  // namespace

void set_durable_writes(bool durable) { durable_flag() = durable; }
bool durable_writes() { return durable_flag(); }

void write_file_atomically(const fs::path& target,
                           const std::function<void(const fs::path& temp)>& write) {
  const std::string shown = target.string();
  replace_atomically(
      target,
      [&](const fs::path& temp, int fd) {
        ::close(fd);  // the writer opens the file by name (OpenCV, lib3mf)
        write(temp);
        if (!durable_writes()) return;
        const int again = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
        if (again < 0) throw IoError(shown, "the written temporary file is gone: " + last_error());
        write_all_and_close(again, {}, shown);
      },
      [&](const fs::path& real) { write(real); });
}

void write_bytes_atomically(const fs::path& target, std::string_view bytes) {
  const std::string shown = target.string();
  replace_atomically(
      target, [&](const fs::path&, int fd) { write_all_and_close(fd, bytes, shown); },
      [&](const fs::path& real) {
        const int fd = ::open(real.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
        if (fd < 0) throw IoError(shown, "cannot open for writing: " + last_error());
        write_all_and_close(fd, bytes, shown);
      });
}

}  // namespace hairfab
