// Every writer replaces its target atomically (util/atomic_file.h): a write
// that fails leaves the old file as it was and no temporary behind; a write
// into a missing folder says so.
#include "hairfab/util/atomic_file.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include <sys/stat.h>

#include "hairfab/core/camera.h"
#include "hairfab/io/byte_reader.h"
#include "hairfab/io/colmap.h"
#include "hairfab/io/dir_field.h"
#include "hairfab/io/image_io.h"
#include "hairfab/io/mesh_io.h"
#include "hairfab/io/strand_io.h"
#include "hairfab/testing/testing.h"

namespace hairfab::io {
namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& path) {
  const std::vector<char> b = read_file_bytes(path);
  return {b.begin(), b.end()};
}

// The names in a folder (temporaries start with '.', so list everything).
std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(e.path().lexically_relative(dir).string());
  return out;
}

TEST(AtomicWrite, OldFileSurvivesAWriteTheFormatCannotHold) {
  testing::TempDir dir;
  const fs::path target = dir / "hair.npy";
  write_strands(testing::make_helix_strands(4, 6), target);
  const std::string before = contents(target);
  // .npy needs one point count for every strand.
  const Strands uneven = testing::make_helix_strands(6, 8, 5, /*vary_counts=*/true);
  EXPECT_THROW(write_strands(uneven, target), InvalidData);
  EXPECT_EQ(contents(target), before);
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"hair.npy"});
}

TEST(AtomicWrite, OldFileSurvivesAWriterThatThrowsMidWay) {
  testing::TempDir dir;
  const fs::path target = dir / "model.ply";
  write_bytes_atomically(target, "the old contents\n");
  fs::path seen;
  EXPECT_THROW(write_file_atomically(target,
                                     [&](const fs::path& temp) {
                                       seen = temp;
                                       // Half a file reaches the disk, then the writer fails.
                                       write_bytes_atomically(temp, "half a fi");
                                       throw std::runtime_error("encoder crashed");
                                     }),
               std::runtime_error);
  EXPECT_EQ(contents(target), "the old contents\n");
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"model.ply"});
  // The temporary was beside the target, hidden, and kept the extension.
  EXPECT_EQ(seen.parent_path(), target.parent_path());
  EXPECT_EQ(seen.filename().string().rfind(".model.ply.tmp-", 0), 0u) << seen;
  EXPECT_EQ(seen.extension(), ".ply");
}

TEST(AtomicWrite, TargetAppearsOnlyWhenComplete) {
  testing::TempDir dir;
  const fs::path target = dir / "new.txt";
  write_file_atomically(target, [&](const fs::path& temp) {
    EXPECT_TRUE(fs::exists(temp));
    EXPECT_FALSE(fs::exists(target));  // nothing under the target name mid-write
    write_bytes_atomically(temp, "done");
  });
  EXPECT_EQ(contents(target), "done");
  EXPECT_EQ(names_in(dir.path()), std::set<std::string>{"new.txt"});
}

// With fsync before the rename (HAIRFAB_DURABLE_WRITES=1), both entry points
// behave the same: the new contents in place, no temporary, the old file
// kept when the writer fails.
TEST(AtomicWrite, DurableWritesReplaceTheSameWay) {
  const bool was = durable_writes();
  set_durable_writes(true);
  testing::TempDir dir;
  const fs::path target = dir / "notes.txt";
  write_bytes_atomically(target, "first");
  EXPECT_EQ(contents(target), "first");
  write_file_atomically(target, [](const fs::path& temp) { write_bytes_atomically(temp, "second"); });
  EXPECT_EQ(contents(target), "second");
  EXPECT_THROW(write_file_atomically(target, [](const fs::path&) { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(contents(target), "second");
  write_strands(testing::make_helix_strands(3, 5), dir / "hair.data");
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"hair.data", "notes.txt"}));
  set_durable_writes(was);
}

TEST(AtomicWrite, MissingFolderGivesAClearIoError) {
  testing::TempDir dir;
  const fs::path missing = dir / "no/such/folder";
  const Strands hair = testing::make_helix_strands(3, 5);
  const TriMesh box = testing::make_box_mesh({0, 0, 0}, {1, 1, 1});
  auto expect_names_folder = [&](const fs::path& target, auto&& write) {
    SCOPED_TRACE(target.string());
    try {
      write();
      ADD_FAILURE() << "no error";
    } catch (const IoError& e) {
      EXPECT_EQ(e.path(), target.string());
      EXPECT_NE(std::string(e.what()).find("folder '" + missing.string() + "' does not exist"),
                std::string::npos)
          << e.what();
    }
  };
  for (StrandFormat f : all_strand_formats()) {
    const fs::path p = missing / ("h." + std::string(strand_format_name(f)));
    expect_names_folder(p, [&] { write_strands(hair, p); });
  }
  for (const char* ext : {"ply", "obj", "stl", "3mf"}) {
    const fs::path p = missing / (std::string("m.") + ext);
    expect_names_folder(p, [&] { write_mesh(box, p); });
  }
  expect_names_folder(missing / "i.png", [&] { write_image(Image(2, 2, 3), missing / "i.png"); });
  expect_names_folder(missing / "f.dir",
                      [&] { write_direction_field({Vec3f(1, 0, 0)}, missing / "f.dir"); });
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(AtomicWrite, AFolderIsNotATarget) {
  testing::TempDir dir;
  fs::create_directories(dir / "out.ply");
  testing::expect_io_error([&] { write_bytes_atomically(dir / "out.ply", "x"); }, "is a folder");
  EXPECT_TRUE(fs::is_directory(dir / "out.ply"));
}

TEST(AtomicWrite, EveryWriterReplacesItsTargetAndLeavesNoTemporary) {
  testing::TempDir dir;
  const Strands hair = testing::make_helix_strands(5, 6);
  const TriMesh box = testing::make_box_mesh({0, 0, 0}, {1, 2, 3});
  std::set<std::string> expected;
  // Twice: once creating each file, once replacing it.
  for (int round = 0; round < 2; ++round) {
    for (StrandFormat f : all_strand_formats()) {
      const std::string name = "h." + std::string(strand_format_name(f));
      write_strands(hair, dir / name);
      expected.insert(name);
    }
    for (const char* ext : {"ply", "obj", "stl", "3mf"}) {
      const std::string name = std::string("m.") + ext;
      write_mesh(box, dir / name);
      expected.insert(name);
    }
    for (const char* ext : {"png", "jpg", "exr"}) {
      const std::string name = std::string("i.") + ext;
      write_image(Image(4, 3, 3), dir / name);
      EXPECT_EQ(read_image(dir / name).width, 4);  // the encoder matched the extension
      expected.insert(name);
    }
    write_direction_field({Vec3f(0, 1, 0)}, dir / "f.dir");
    expected.insert("f.dir");
    Scene scene;
    scene.views.push_back(
        {Camera::look_at({0, 0, 3}, {0, 0, 0}, {0, 1, 0}, 40, 64, 48), "a.png", ""});
    write_colmap_text(scene, dir / "sparse");
    for (const char* f : {"sparse", "sparse/cameras.txt", "sparse/images.txt", "sparse/points3D.txt"})
      expected.insert(f);
    EXPECT_EQ(names_in(dir.path()), expected) << "round " << round;
  }
  EXPECT_TRUE(testing::strands_match(read_strands(dir / "h.data"), hair, 1e-6f));
}

TEST(AtomicWrite, ReplacedFileKeepsItsPermissions) {
  testing::TempDir dir;
  const fs::path target = dir / "shared.obj";
  write_bytes_atomically(target, "old");
  fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  write_bytes_atomically(target, "new");
  EXPECT_EQ(contents(target), "new");
  EXPECT_EQ(fs::status(target).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

TEST(AtomicWrite, ASymbolicLinkIsFollowed) {
  testing::TempDir dir;
  write_bytes_atomically(dir / "real.data", "old");
  fs::create_symlink("real.data", dir / "link.data");
  write_bytes_atomically(dir / "link.data", "new");
  EXPECT_TRUE(fs::is_symlink(dir / "link.data"));
  EXPECT_EQ(contents(dir / "real.data"), "new");
  EXPECT_EQ(names_in(dir.path()), (std::set<std::string>{"link.data", "real.data"}));
}

}  // namespace
}  // namespace hairfab::io
