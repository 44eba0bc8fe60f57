"""pytest suite of the `hairfab` Python module (python/).

Run by ctest (`python`) as `/usr/bin/python3 -m pytest tests/python/test_module.py`
with PYTHONPATH at <build>/python.
"""
import gc
import threading
import time

import shutil

import numpy as np
import pytest

import hairfab


# ---------------------------------------------------------------- fixtures


def random_strands(num_strands=6, points=9, seed=3):
    """Equal point counts, so that every format (.npy and .tfx included) holds them."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(-5, 5, size=(num_strands * points, 3)).astype(np.float32)
    return pts, np.full(num_strands, points)


@pytest.fixture(scope="module")
def head():
    return hairfab.head_mesh(resolution=16)


@pytest.fixture(scope="module")
def hairstyle(head):
    # Few hundred short strands: the printable and render tests stay fast.
    return hairfab.generate(style="short", count=300, points_per_strand=16, seed=5)


def fast_printable_options():
    """A small remeshing target keeps printable() at a few seconds."""
    return {"remeshing": {"target_faces": 20000}}


# ---------------------------------------------------------------- arrays


def test_strands_from_numpy_and_back():
    pts, counts = random_strands()
    s = hairfab.Strands(pts, counts=counts, unit="cm")
    assert len(s) == s.num_strands == 6 and s.num_points == 54
    assert s.points.dtype == np.float32 and s.points.shape == (54, 3)
    assert np.array_equal(s.points, pts)
    assert np.array_equal(s.offsets, np.arange(0, 55, 9))
    assert np.array_equal(s.counts, counts)
    assert s.unit == "cm"
    assert np.array_equal(s.strand(-1), pts[45:])
    # offsets describe the same strands as counts
    t = hairfab.Strands(pts, offsets=s.offsets)
    assert np.array_equal(t.points, s.points) and np.array_equal(t.offsets, s.offsets)
    u = hairfab.Strands.from_list([pts[:9], pts[9:20]])
    assert np.array_equal(u.counts, [9, 11])


def test_strands_construction_errors():
    pts, _ = random_strands()
    with pytest.raises(hairfab.InvalidArgument, match="sum to 10, but there are 54 points"):
        hairfab.Strands(pts, counts=[5, 5])
    with pytest.raises(hairfab.InvalidArgument, match=r"points: expects an \(N, 3\) array"):
        hairfab.Strands(pts[:, :2], counts=[54])
    with pytest.raises(hairfab.InvalidArgument, match="thickness: expects 54 rows"):
        hairfab.Strands(pts, counts=[54], thickness=np.ones(3))
    with pytest.raises(hairfab.InvalidArgument, match="unit"):
        hairfab.Strands(pts, counts=[54], unit="furlong")


def test_views_share_memory_and_keep_the_object_alive():
    pts, counts = random_strands()
    s = hairfab.Strands(pts, counts=counts, thickness=np.full(54, 0.01))
    a, b = s.points, s.points
    assert np.shares_memory(a, b)  # both views of the one C++ buffer
    assert not np.shares_memory(a, pts)  # construction copied
    a[0, 0] = 42.0
    assert s.points[0, 0] == 42.0 and s.strand(0)[0, 0] == 42.0
    assert np.shares_memory(s.thickness, s.thickness)
    with pytest.raises(ValueError):
        s.offsets[1] = 3  # read-only: offsets carry the invariants
    # Assigning an attribute of the same size writes into the buffer views see.
    t = s.thickness
    s.thickness = np.full(54, 0.5)
    assert np.all(t == 0.5)
    s.colors = np.zeros((54, 3))
    assert s.colors.shape == (54, 3)
    s.colors = None
    assert s.colors is None
    # A view keeps its Strands alive after the last Python reference goes.
    view = hairfab.Strands(pts, counts=counts).points
    gc.collect()
    assert view.base is not None and np.array_equal(view, pts)


def test_mesh_views(head):
    v, f = head.vertices, head.faces
    assert v.dtype == np.float32 and v.shape == (head.num_vertices, 3)
    assert f.dtype == np.uint32 and f.shape == (head.num_faces, 3)
    assert np.shares_memory(v, head.vertices) and np.shares_memory(f, head.faces)
    assert not f.flags.writeable and v.flags.writeable
    assert head.normals is not None and np.shares_memory(head.normals, head.normals)
    assert "scalp" in head.scalars
    m = hairfab.TriMesh(v, f.astype(np.int64), unit="cm")
    assert m.num_faces == head.num_faces and m.area() == pytest.approx(head.area(), rel=1e-6)
    assert m.signed_volume() > 0
    with pytest.raises(hairfab.InvalidArgument, match="faces: index 3 of face 0"):
        hairfab.TriMesh(v[:3], np.array([[0, 1, 3]]))


def test_camera_and_scene_round_trip(tmp_path):
    cam = hairfab.Camera.look_at(eye=(0, 0, 50), target=(0, 0, 0), fov=40, width=64, height=48)
    assert cam.K.shape == (3, 3) and cam.R.shape == (3, 3) and cam.t.shape == (3,)
    assert np.allclose(cam.R @ cam.R.T, np.eye(3))
    assert np.allclose(cam.center, [0, 0, 50])
    px = cam.project(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 100.0]]))
    assert np.allclose(px[0], [32, 24]) and np.all(np.isnan(px[1]))  # centre; behind the camera
    scene = hairfab.Scene([hairfab.View(cam, "a.png"), hairfab.View(cam, "b.png")])
    hairfab.write_colmap(scene, tmp_path)
    back = hairfab.read_colmap(tmp_path)
    assert len(back) == 2 and back[1].image_name == "b.png"
    assert np.allclose(back[0].camera.K, cam.K) and np.allclose(back[0].camera.R, cam.R, atol=1e-12)
    assert np.allclose(back[0].camera.t, cam.t)
    hairfab.write_colmap_binary(scene, tmp_path / "bin")
    for back in (hairfab.read_colmap_binary(tmp_path / "bin"), hairfab.read_colmap(tmp_path / "bin")):
        assert len(back) == 2 and back[1].image_name == "b.png"
        assert np.allclose(back[0].camera.K, cam.K) and np.allclose(back[0].camera.t, cam.t)
    cv = hairfab.Camera("OPENCV", 64, 48, fx=50, fy=51, cx=32, cy=24, k1=-0.1, k2=0.01, p1=1e-3, p2=-2e-3)
    assert cv.model == "OPENCV" and cv.k2 == 0.01 and cv.p1 == 1e-3 and cv.p2 == -2e-3


# ---------------------------------------------------------------- files


@pytest.mark.parametrize("fmt", hairfab.strand_formats())
def test_numpy_strands_file_numpy_round_trip(tmp_path, fmt):
    pts, counts = random_strands()
    path = tmp_path / f"hair.{fmt}"
    hairfab.write_strands(hairfab.Strands(pts, counts=counts), path)
    back = hairfab.read_strands(path)
    # Every writer round-trips the points bit-exactly (docs/formats.md).
    assert np.array_equal(back.counts, counts)
    assert np.array_equal(back.points, pts)


def test_mesh_formats_round_trip(tmp_path, head):
    for fmt in hairfab.mesh_formats():
        path = tmp_path / f"head.{fmt}"
        hairfab.write_mesh(head, path)
        back = hairfab.read_mesh(str(path))
        assert back.num_faces == head.num_faces, fmt
        assert np.allclose(back.vertices[back.faces].mean(axis=1).mean(axis=0),
                           head.vertices[head.faces].mean(axis=1).mean(axis=0), atol=1e-4), fmt


def test_image_and_direction_field_files(tmp_path):
    img = np.random.default_rng(1).uniform(size=(12, 16, 3)).astype(np.float32)
    hairfab.write_image(img, tmp_path / "a.exr")
    back = hairfab.read_image(tmp_path / "a.exr")
    assert back.shape == (12, 16, 3) and np.array_equal(back, img)
    assert not back.flags.owndata  # the decoded pixels, handed over without a copy
    hairfab.write_image(img[:, :, 0], tmp_path / "g.png")
    gray = hairfab.read_image(tmp_path / "g.png")
    assert gray.shape == (12, 16) and np.abs(gray - img[:, :, 0]).max() <= 0.5 / 255 + 1e-6
    d = np.random.default_rng(2).normal(size=(7, 3)).astype(np.float32)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    hairfab.write_direction_field(d, tmp_path / "m.dir")
    assert np.array_equal(hairfab.read_direction_field(tmp_path / "m.dir"), d)


# ---------------------------------------------------------------- errors


def test_exception_hierarchy():
    assert issubclass(hairfab.InvalidArgument, hairfab.Error) and issubclass(hairfab.InvalidArgument, ValueError)
    assert issubclass(hairfab.IoError, hairfab.Error) and issubclass(hairfab.IoError, OSError)
    assert issubclass(hairfab.InvalidData, hairfab.Error) and issubclass(hairfab.InvalidData, ValueError)
    assert issubclass(hairfab.NotPrintableError, hairfab.Error)


def test_truncated_file_raises_io_error_naming_it(tmp_path):
    pts, counts = random_strands()
    path = tmp_path / "cut.data"
    hairfab.write_strands(hairfab.Strands(pts, counts=counts), path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(hairfab.IoError) as info:
        hairfab.read_strands(path)
    assert str(path) in str(info.value) and info.value.path == str(path)
    assert info.value.byte_offset is not None
    assert isinstance(info.value, OSError)
    with pytest.raises(hairfab.IoError, match="missing.ply"):
        hairfab.read_mesh(tmp_path / "missing.ply")


def test_bad_option_value_names_the_dotted_path(hairstyle):
    with pytest.raises(hairfab.InvalidArgument, match=r"^count must be in \[1, 2000000\], got 0$"):
        hairfab.generate(count=0)
    with pytest.raises(hairfab.InvalidArgument, match=r"^no_such_option is not an option here$"):
        hairfab.generate(no_such_option=1)
    with pytest.raises(hairfab.InvalidArgument, match=r"^style expects straight, wavy, curly, long or short"):
        hairfab.generate(style="bald")
    with pytest.raises(hairfab.InvalidArgument, match=r"^head_options\.scale must be in"):
        hairfab.generate(count=10, head_options={"scale": 1000})
    # A function with several options structs: the first segment names the group.
    with pytest.raises(hairfab.InvalidArgument, match=r"^framing\.vertical_fov_deg must be in \(0, 170\), got 500$"):
        hairfab.render(hairstyle, width=8, height=8, framing={"vertical_fov_deg": 500})
    with pytest.raises(hairfab.InvalidArgument, match=r"^scene\.radius must be >= 0, got -1$"):
        hairfab.render(hairstyle, width=8, height=8, scene__radius=-1)
    # The integrator is HairRenderOptions' declared field, as --integrator.
    with pytest.raises(hairfab.InvalidArgument, match=r"^integrator expects dual or path, got 'bogus'$"):
        hairfab.render(hairstyle, width=8, height=8, integrator="bogus")
    message = r"^chen\.poisson\.depth must be in \[5, 12\], got 14$"
    for kwargs in ({"chen": {"poisson": {"depth": 14}}}, {"chen__poisson__depth": 14},
                   {"chen.poisson.depth": 14}):
        with pytest.raises(hairfab.InvalidArgument, match=message) as info:
            hairfab.printable(hairstyle, **kwargs)
        assert isinstance(info.value, ValueError)


def test_options_listing():
    fields = {f["path"]: f for f in hairfab.options("generate")}
    assert fields["count"]["default"] == 10000 and fields["count"]["range"] == "in [1, 2000000]"
    assert fields["count"]["type"] == "int" and fields["count"]["flag"] == "count"
    assert fields["length"]["default"] is None and fields["length"]["default_text"] == "auto"
    assert fields["length"]["unit"] == "cm"
    assert any(p.startswith("head_options.") for p in fields)
    assert "printable" in hairfab.option_functions()
    with pytest.raises(hairfab.InvalidArgument, match="knows no function 'nope'"):
        hairfab.options("nope")


# ---------------------------------------------------------------- strands


def test_generate_is_deterministic_and_in_cm():
    a = hairfab.generate(count=50, points_per_strand=8, seed=2)
    b = hairfab.generate(count=50, points_per_strand=8, seed=2)
    assert a == b and a.unit == "cm" and len(a) == 50 and np.all(a.counts == 8)
    assert a.thickness is not None and a.root_uv.shape == (50, 2)


def test_strand_operations(hairstyle, head):
    st = hairfab.stats(hairstyle)
    assert st["num_strands"] == 300 and st["unit"] == "cm"
    m = hairfab.measure(hairstyle)
    assert m["length"].shape == (300,) and np.all(m["length"] > 0)
    assert st["strand_length.mean"] == pytest.approx(m["length"].mean(), rel=1e-9)
    # The strands at least as long as the median survive the filter, and only those.
    median = float(np.median(m["length"]))
    kept = hairfab.filter(hairstyle, key="length", min=median)
    assert len(kept) == int(np.sum(m["length"] >= median)) and 0 < len(kept) < len(hairstyle)
    assert np.all(hairfab.measure(kept)["length"] >= median)
    few = hairfab.subsample(hairstyle, count=40)
    assert len(few) == 40
    moved = hairfab.transform(few, matrix=np.eye(4))
    assert np.array_equal(moved.points, few.points)
    shifted = hairfab.transform(few, matrix=[[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    assert np.allclose(shifted.points[:, 0] - few.points[:, 0], 2)
    mm = hairfab.transform(few, to_unit="mm")
    assert mm.unit == "mm" and np.allclose(mm.points, few.points * 10, rtol=1e-6)
    smooth = hairfab.smooth(few)
    assert smooth.num_points == few.num_points and np.array_equal(smooth.points[few.offsets[:-1]],
                                                                   few.points[few.offsets[:-1]])
    resampled = hairfab.resample(few)
    assert len(resampled) == len(few)
    tubes = hairfab.tubify(few)
    assert tubes.num_faces > 0 and tubes.directions is not None
    # NaN points are dropped by autofix and counted in its report.
    broken = few.copy()
    broken.points[3] = np.nan
    fixed, report = hairfab.autofix(broken)
    assert report["non_finite_points"] == 1 and fixed.num_points == few.num_points - 1
    pen = hairfab.penetration(few, head)
    assert pen["num_points_tested"] > 0
    pushed, pen_report = hairfab.penetration(few, head, fix=True)
    assert pushed.num_points == few.num_points and "num_points_moved" in pen_report


# ---------------------------------------------------------------- pipelines


def test_printable_on_a_generated_hairstyle(hairstyle, head):
    mesh, report = hairfab.printable(hairstyle, head, **fast_printable_options())
    assert isinstance(mesh, hairfab.TriMesh) and mesh.num_faces > 1000
    assert report["check"]["printable"] is True and report["check"]["closed"] is True
    assert report["input_strands"] == 300
    assert mesh.directions is not None and mesh.directions.shape == (mesh.num_vertices, 3)
    # The same mesh checked on its own, at the pipeline's print size.
    check = hairfab.check(mesh, print_height_mm=200)
    assert check["printable"] is True and check["closed"] and check["edge_manifold"] and check["oriented"]
    assert check["shells"] >= 1 and check["volume"] > 0
    # compare() measures what the pipeline measured (every strand point: 4800 < its cap).
    fidelity = hairfab.compare(mesh, hairstyle)
    assert fidelity["strand_points"] == report["fidelity"]["strand_points"] == 4800
    assert fidelity["mean_distance"] == pytest.approx(report["fidelity"]["mean_distance"], rel=1e-9)
    assert fidelity["hausdorff"] >= fidelity["max_distance"] > fidelity["mean_distance"] > 0


def test_check_reports_an_open_mesh(head):
    open_mesh = hairfab.TriMesh(head.vertices, head.faces[1:])
    report = hairfab.check(open_mesh)
    assert report["printable"] is False and report["closed"] is False and report["boundary_edges"] == 3


# ---------------------------------------------------------------- render


def test_small_render():
    # Denser than the printable fixture, so that fibres cover whole pixels.
    hair_style = hairfab.generate(style="straight", count=2000, points_per_strand=16, seed=5)
    rgb, alpha = hairfab.render(hair_style, width=64, height=48, return_alpha=True)
    assert rgb.shape == (48, 64, 3) and rgb.dtype == np.float32 and alpha.shape == (48, 64)
    assert np.all(np.isfinite(rgb))
    hair, empty = alpha > 0.9, alpha == 0
    assert hair.sum() > 100 and empty.sum() > 100
    # Background (Bonneel et al.'s blue) where no ray hit hair; hair pixels differ from it.
    assert np.allclose(rgb[empty], [0, 0, 1])
    assert np.abs(rgb[hair] - [0, 0, 1]).sum(axis=1).min() > 0.1
    # Keyword options reach the renderer: another background, the same hair.
    red, red_alpha = hairfab.render(hair_style, width=64, height=48, background=[1, 0, 0], return_alpha=True)
    assert np.array_equal(red_alpha, alpha) and np.allclose(red[empty], [1, 0, 0])


def test_render_mesh_preview(head):
    rgb = hairfab.render(head, view="left", width=40, height=30)
    assert rgb.shape == (30, 40, 3) and np.all(np.isfinite(rgb))
    assert rgb.std() > 0.01  # the head against the white background


def test_render_releases_the_gil(hairstyle):
    """While a render runs in a thread, this thread keeps running Python.

    A call that held the GIL would stall the loop below for its whole length
    (one gap as long as the render); with the GIL released, the gaps between
    ticks stay at the sleep's millisecond.
    """
    done = threading.Event()
    result = {}

    def work():
        t0 = time.perf_counter()
        result["image"] = hairfab.render(hairstyle, width=320, height=240, integrator="path")
        result["seconds"] = time.perf_counter() - t0
        done.set()

    worker = threading.Thread(target=work)
    last = time.perf_counter()
    worker.start()
    longest_gap = 0.0
    while not done.is_set():
        time.sleep(0.001)
        now = time.perf_counter()
        longest_gap, last = max(longest_gap, now - last), now
    worker.join()
    assert result["image"].shape == (240, 320, 3)
    assert result["seconds"] > 0.1, "the render is too short to tell"
    assert longest_gap < 0.5 * result["seconds"], (longest_gap, result["seconds"])


def test_capture_writes_a_colmap_folder(tmp_path, hairstyle):
    out = tmp_path / "cap"
    summary = hairfab.capture(hairstyle, out, rig="ring8", cameras={"width": 32, "height": 24},
                              render={"samples_per_pixel": 1})
    assert summary["views"] == 8 and summary["width"] == 32
    for sub, ext in (("images", "png"), ("masks", "png"), ("depth", "exr"), ("normals", "exr"),
                     ("orientation", "exr")):
        assert (out / sub / f"view_007.{ext}").is_file(), sub
    scene = hairfab.read_colmap(out / "sparse" / "0")
    assert len(scene) == 8 and scene[0].camera.width == 32
    mask = hairfab.read_image(out / "masks" / "view_000.png")
    depth = hairfab.read_image(out / "depth" / "view_000.exr")
    assert mask.shape == (24, 32) and np.array_equal(mask > 0, depth > 0) and mask.max() == 1.0


def test_log_level_and_progress():
    hairfab.set_log_level("silent")
    hairfab.set_log_level("warning")
    hairfab.set_progress(False)
    with pytest.raises(hairfab.InvalidArgument, match="level"):
        hairfab.set_log_level("loud")


# ---------------------------------------------------------------- stylization


def test_stylize_image_smooths_along_the_stripes_and_keeps_the_mask_out():
    rng = np.random.default_rng(4)
    y = np.arange(64)[:, None] * np.ones((1, 64))
    clean = 0.5 + 0.3 * np.sin(2 * np.pi * y / 16)
    noisy = np.clip(clean + rng.normal(0, 0.1, clean.shape), 0, 1)
    image = np.repeat(noisy[:, :, None], 3, axis=2).astype(np.float32)
    mask = np.zeros((64, 64), np.float32)
    mask[:, :40] = 1
    out = hairfab.stylize_image(image, mask, iterations=2, lic={"sigma_t": 8})
    assert out.shape == image.shape
    # Noise along the rows (the hair's direction) drops inside the mask;
    # outside it the image is untouched.
    assert out[8:56, 8:32, 0].std(axis=1).mean() < 0.5 * image[8:56, 8:32, 0].std(axis=1).mean()
    np.testing.assert_array_equal(out[:, 40:], image[:, 40:])
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.stylize_image(image, iterations=0)
    assert "lic.sigma_t" in [o["path"] for o in hairfab.options("stylize_image")]


def test_stylize_colors_a_proxy_from_a_capture(tmp_path, hairstyle, head):
    # The head is the proxy (closed; no hair_mask: all of it is stylized),
    # seen by a ring8 capture of the hair on it.
    out = tmp_path / "cap"
    hairfab.capture(hairstyle, out, head=head, rig="ring8", cameras={"width": 64, "height": 48},
                    render={"samples_per_pixel": 1})
    # Without masks (every pixel may colour the proxy): at 64x48 the sparse
    # fibres' masks cover almost none of the head, whose vertices are all
    # "hair" here; a missing masks/ folder means no masks.
    shutil.rmtree(out / "masks")
    mesh, report = hairfab.stylize(head, out, iterations=1, displacement={"phi_mm": 2}, print_height_mm=50)
    assert mesh.num_vertices == head.num_vertices
    colors = mesh.colors
    assert colors.shape == (head.num_vertices, 3) and np.isfinite(colors).all()
    assert 0 <= colors.min() and colors.max() <= 1
    assert report["check"]["printable"] and report["counters"]["views"] == 8
    assert any(s["name"] == "gathering" for s in report["stages"])
    (tmp_path / "tri.txt").write_text("# a triangle across the wisp\n0 1 0\n")
    mesh2, _ = hairfab.stylize(head, out, iterations=1, profile=str(tmp_path / "tri.txt"), print_height_mm=50)
    assert mesh2.num_vertices == head.num_vertices
    with pytest.raises(hairfab.IoError):
        hairfab.stylize(head, out, profile=str(tmp_path / "nope.txt"))
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.stylize(head, out, iterations=0)
    with pytest.raises(hairfab.IoError):
        hairfab.stylize(head, tmp_path / "nothing_here")
    assert "displacement.phi_mm" in [o["path"] for o in hairfab.options("stylize")]


def test_orientation_map_of_vertical_stripes_is_half_pi():
    x = np.arange(48)[None, :] * np.ones((48, 1))
    image = (0.5 + 0.4 * np.sin(2 * np.pi * x / 8)).astype(np.float32)
    o = hairfab.orientation_map(image)
    assert o.shape == (48, 48, 3)
    assert abs(o[24, 24, 0] - np.pi / 2) < 0.02 and o[24, 24, 1] > 0.9 and o[24, 24, 2] == 1


def test_orientation_field_recovers_stripe_angles():
    # Stripes running from lower left to upper right on screen: pi/4.
    y, x = np.mgrid[0:64, 0:64]
    image = (0.5 + 0.4 * np.sin(2 * np.pi * (x + y) / np.sqrt(2) / 6)).astype(np.float32)
    levels = hairfab.orientation_field(image, orientations=90, levels=2)
    assert [l.shape for l in levels] == [(64, 64, 3), (32, 32, 3)]
    centre = levels[0][16:48, 16:48]
    assert abs(np.median(centre[..., 0]) - np.pi / 4) < np.radians(1)
    assert np.median(centre[..., 1]) > 0.5 and (centre[..., 2] == 1).all()
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.orientation_field(image, orientations=1)


def test_mvs_reconstructs_oriented_points_and_grows_strands(tmp_path, hairstyle, head):
    cap = tmp_path / "cap"
    hairfab.capture(hairstyle, cap, head=head, rig="tpose32", cameras={"width": 160, "height": 108},
                    render={"samples_per_pixel": 1})
    # Two T groups (views 0-7), truth orientations (the oracle) and the truth metrics.
    r = hairfab.mvs(cap, views=list(range(8)), oracle=str(cap), truth=str(cap), head=head,
                    depth={"labels": 32}, mesh=False)
    n = r["positions"].shape[0]
    assert n > 20 and r["normals"].shape == (n, 3) and r["directions"].shape == (n, 3)
    np.testing.assert_allclose(np.linalg.norm(r["directions"], axis=1), 1, atol=1e-3)
    assert set(np.unique(r["view"])) <= {0, 4}
    assert sum(d is not None for d in r["depths"]) == 2
    metrics = dict(r["report"]["metrics"])
    assert metrics["orientation.within_10deg"] == 1.0  # the oracle's own fields
    assert metrics["points.median_mm"] < 10
    assert r["strands"] is not None and r["strands"].num_strands > 0
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.mvs(cap, views=[0])
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.mvs(cap, method="sgm")
    assert "depth.labels" in [o["path"] for o in hairfab.options("mvs")]


def test_appearance_database_estimate_and_feature(tmp_path, head):
    hair = hairfab.generate(style="straight", count=2000, points_per_strand=12, seed=3)
    db = tmp_path / "db.hfdb"
    small = dict(samples=12, configurations=3, width=64, height=48, samples_per_pixel=1,
                 feature={"clusters": 12, "min_pixels": 100})
    report = hairfab.build_appearance_db(hair, db, head=head, name="straight", **small)
    assert dict(report["counters"])["samples"] == 12
    d = hairfab.read_appearance_db(db)
    assert d["complete"] and d["params"].shape == (12, 6) and d["hairstyle"]["name"] == "straight"
    assert d["params"][:, 2:5].min() >= 2 and d["params"][:, 2:5].max() <= 20  # sec. 4.2 lobes
    # A database feature against itself, and against another sample.
    f0, f1 = d["features"][0], d["features"][1]
    assert hairfab.earth_movers_distance(f0, f0) == 0
    assert hairfab.earth_movers_distance(f0, f1) == pytest.approx(hairfab.earth_movers_distance(f1, f0))
    assert abs(f0["weights"].sum() - 1) < 1e-4
    # The feature of an image of two flat colours: two clusters.
    img = np.zeros((40, 40, 3), np.float32)
    img[:, :20] = (0.4, 0.2, 0.1)
    img[:, 20:] = (0.05, 0.05, 0.05)
    sig = hairfab.color_signature(img, np.ones((40, 40), np.float32), clusters=8, min_pixels=10)
    assert len(sig["weights"]) == 2 and sig["colors"].shape == (2, 3)
    # Estimate a photo of the database's size: the dict of the CLI's JSON.
    photo = np.full((48, 64, 3), 0.1, np.float32)
    photo[10:40, 12:52] = (0.5, 0.3, 0.15)
    mask = np.zeros((48, 64), np.float32)
    mask[10:40, 12:52] = 1
    est = hairfab.estimate_appearance(photo, [str(db)], mask=mask, top_k=3, photo={"grabcut_iterations": 3})
    assert est["hairstyle"] == "straight" and len(est["top_k"]) == 3
    assert est["top_k"][0]["distance"] <= est["top_k"][1]["distance"]
    assert "--melanin" in est["render_command"]
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.estimate_appearance(photo, [str(db)], mask=mask[:20])
    with pytest.raises(hairfab.InvalidArgument):
        hairfab.build_appearance_db(hair, tmp_path / "x.hfdb", samples=0)
