#include "hairfab/util/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <random>
#include <string>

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
// permission bits are kept.
fs::path create_temp_beside(const fs::path& target, const std::string& shown,
                            const struct stat* existing) {
  std::mt19937_64 rng(std::random_device{}() ^ (std::uint64_t(::getpid()) << 32));
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path temp = temp_name(target, rng);
    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0) {
      if (errno == EEXIST) continue;
      const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
      throw IoError(shown, "cannot create a temporary file in '" + dir.string() +
                               "': " + last_error());
    }
    if (existing) (void)::fchmod(fd, existing->st_mode & 07777);  // best effort
    ::close(fd);
    return temp;
  }
  throw IoError(shown, "cannot find a free temporary file name beside it");
}

// fsync before the rename: otherwise a power loss shortly after could leave
// the new name pointing at a file whose data never reached the disk.
void flush_to_disk(const fs::path& temp, const std::string& shown) {
  const int fd = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(shown, "the written temporary file is gone: " + last_error());
  const int rc = ::fsync(fd);
  const std::string why = rc != 0 ? last_error() : "";
  ::close(fd);
  if (rc != 0) throw IoError(shown, "flushing to disk failed: " + why);
}

}  // namespace

void write_file_atomically(const fs::path& target,
                           const std::function<void(const fs::path& temp)>& write) {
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
    // A device or FIFO (/dev/null, a pipe): a rename would replace the node
    // itself, so write through it; atomicity means nothing there anyway.
    write(real);
    return;
  }

  const fs::path temp = create_temp_beside(real, shown, exists ? &st : nullptr);
  try {
    write(temp);
    flush_to_disk(temp, shown);
    if (::rename(temp.c_str(), real.c_str()) != 0)
      throw IoError(shown, "cannot rename the temporary file into place: " + last_error());
  } catch (...) {
    fs::remove(temp, ec);
    throw;
  }
}

void write_bytes_atomically(const fs::path& target, std::string_view bytes) {
  write_file_atomically(target, [&](const fs::path& temp) {
    const int fd = ::open(temp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd < 0) throw IoError(target.string(), "cannot open for writing: " + last_error());
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const std::string why = n < 0 ? last_error() : "no progress";
        ::close(fd);
        throw IoError(target.string(), "write failed after " + std::to_string(done) + " of " +
                                           std::to_string(bytes.size()) + " bytes: " + why);
      }
      done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) throw IoError(target.string(), "write failed: " + last_error());
  });
}

}  // namespace hairfab
