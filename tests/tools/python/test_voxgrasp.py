"""The Python module against the command line: the same plan from numpy as from `voxgrasp plan`
on the same depth image, models and seed; clear exceptions for bad input; the GIL released while
planning; one Planner per thread."""
import json
import os
import subprocess
import threading

import numpy as np
import pytest
import voxgrasp

SETTINGS = dict(starts=2, seed=3)


def cli_plan(voxgrasp_bin, scene, models, out, prior, grasp_type):
    """`voxgrasp plan` with SETTINGS, run from an empty folder; returns plan.json."""
    os.makedirs(out, exist_ok=True)
    r = subprocess.run([voxgrasp_bin, "plan", "--depth", os.path.join(scene, "depth.png"), "--camera",
                        os.path.join(scene, "camera.yaml"), "--models", models, "--prior", prior, "--type",
                        grasp_type, "--starts", str(SETTINGS["starts"]), "--seed", str(SETTINGS["seed"]),
                        "--out", out], cwd=out, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(os.path.join(out, "plan.json")) as f:
        return json.load(f)


@pytest.fixture(scope="module")
def camera(scene):
    return voxgrasp.Camera.from_yaml(os.path.join(scene, "camera.yaml"))


@pytest.fixture(scope="module")
def planner(models):
    return voxgrasp.Planner(models, hand="allegro_right", **SETTINGS)


def test_png_reader_matches_read_depth(scene, depth_mm):
    metres = voxgrasp.read_depth(os.path.join(scene, "depth.png"))
    assert metres.dtype == np.float32 and metres.shape == depth_mm.shape
    assert np.array_equal(metres, np.float32(0.001) * depth_mm.astype(np.float32))


@pytest.mark.parametrize("prior,grasp_type", [("mdn", "side"), ("gmm", "overhead"), ("uniform", "side")])
def test_same_plan_as_the_command_line(tmp_path, voxgrasp_bin, scene, models, camera, planner, depth_mm, prior,
                                       grasp_type):
    expected = cli_plan(voxgrasp_bin, scene, models, str(tmp_path), prior, grasp_type)
    for depth in (depth_mm, voxgrasp.read_depth(os.path.join(scene, "depth.png"))):  # uint16 mm, float32 m
        plan = planner.plan(depth, camera, prior=prior, grasp_type=grasp_type)
        assert plan.theta.shape == (14,)
        np.testing.assert_allclose(plan.theta, expected["config"], rtol=0, atol=1e-12)
        assert plan.success_probability == pytest.approx(expected["success_probability"], abs=1e-12)
        assert plan.grasp_type == grasp_type and plan.prior == prior
        assert plan.status in ("success", "collision")
        assert set(plan.joints) == set(expected["joints"])
        for name, angle in expected["joints"].items():
            assert plan.joints[name] == pytest.approx(angle, abs=1e-12)
        camera_pose = plan.palm_pose["camera"]
        assert camera_pose.shape == (4, 4)
        np.testing.assert_allclose(camera_pose[:3, 3], expected["palm_pose"]["camera"]["position"], atol=1e-12)
        world = plan.palm_pose["world"]  # the rendered camera has a pose
        np.testing.assert_allclose(world, camera.world_from_camera @ camera_pose, atol=1e-12)
        np.testing.assert_allclose(plan.object.camera_from_object @ plan.palm_pose["object"], camera_pose,
                                   atol=1e-12)
        assert set(plan.timings) >= {"perception", "encoder", "planning", "total", "call"}
        assert json.loads(plan.to_json())["config"] == pytest.approx(expected["config"], abs=1e-12)


def test_perceive_then_plan_the_object(planner, camera, depth_mm):
    obj = voxgrasp.perceive(depth_mm, camera)
    assert obj.voxels.shape == (32, 32, 32) and obj.voxels.dtype == np.uint8 and obj.voxels.sum() > 0
    assert obj.size.shape == (3,) and np.all(obj.size > 0.01)
    assert obj.camera_from_object.shape == (4, 4) and obj.object_points.shape[1] == 3
    direct = planner.plan(depth_mm, camera)
    from_object = planner.plan(None, camera, object=obj)
    np.testing.assert_array_equal(from_object.theta, direct.theta)
    np.testing.assert_array_equal(obj.voxels, direct.object.voxels)


def test_simulate(planner, camera, depth_mm, scene):
    plan = planner.plan(depth_mm, camera)
    outcome = voxgrasp.simulate(plan, scene, judge="both")
    assert outcome["quasi_static"]["outcome"] in ("held", "collision", "no_contact", "slipped", "pushed")
    assert outcome["mujoco"]["outcome"] in ("held", "dropped", "pushed", "collision", "no_contact")
    assert outcome["quasi_static"]["held"] == (outcome["quasi_static"]["outcome"] == "held")


def test_camera_from_intrinsics(camera):
    c = voxgrasp.Camera(camera.fx, camera.fy, camera.cx, camera.cy, camera.width, camera.height)
    assert (c.width, c.height, c.fx) == (camera.width, camera.height, camera.fx) and c.world_from_camera is None
    with pytest.raises(voxgrasp.Error, match="image size 0x480 must be positive"):
        voxgrasp.Camera(300, 300, 100, 100, 0, 480)


def test_wrong_dtype(planner, camera, depth_mm):
    with pytest.raises(TypeError, match="dtype float64.*uint16.*float32"):
        planner.plan(depth_mm.astype(np.float64), camera)
    with pytest.raises(TypeError, match="dtype int32"):
        voxgrasp.perceive(depth_mm.astype(np.int32), camera)


def test_wrong_shape(planner, camera, depth_mm):
    with pytest.raises(ValueError, match=r"shape \(424, 512, 1\); expected 2-D"):
        planner.plan(depth_mm[:, :, None], camera)
    with pytest.raises(ValueError, match="depth image is 512x100 but the camera is 512x424"):
        planner.plan(np.ascontiguousarray(depth_mm[:100]), camera)


def test_non_contiguous(planner, camera, depth_mm):
    wide = np.zeros((depth_mm.shape[0], 2 * depth_mm.shape[1]), dtype=np.uint16)
    wide[:, ::2] = depth_mm
    with pytest.raises(ValueError, match="not C-contiguous"):
        planner.plan(wide[:, ::2], camera)
    with pytest.raises(ValueError, match="not C-contiguous"):
        planner.plan(np.asfortranarray(depth_mm), camera)
    assert planner.plan(np.ascontiguousarray(wide[:, ::2]), camera) is not None


def test_missing_models_folder_has_the_command_line_message(tmp_path, voxgrasp_bin, scene):
    missing = str(tmp_path / "no_models")
    with pytest.raises(voxgrasp.Error) as e:
        voxgrasp.Planner(missing)
    r = subprocess.run([voxgrasp_bin, "plan", "--depth", os.path.join(scene, "depth.png"), "--camera",
                        os.path.join(scene, "camera.yaml"), "--models", missing, "--out", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode != 0
    assert str(e.value) == f"models: folder {missing} does not exist"
    assert r.stderr.strip() == f"voxgrasp: error: {e.value}"


def test_missing_prior_file(tmp_path, models, camera, depth_mm):
    only = tmp_path / "only_classifier"
    only.mkdir()
    os.symlink(os.path.join(models, "classifier.h5"), only / "classifier.h5")
    planner = voxgrasp.Planner(str(only))  # the classifier alone is enough to start
    with pytest.raises(voxgrasp.Error, match="mdn.h5 is missing"):
        planner.plan(depth_mm, camera, prior="mdn")
    assert planner.plan(depth_mm, camera, prior="uniform") is not None


def test_bad_settings_and_names(models, planner, camera, depth_mm):
    with pytest.raises(voxgrasp.Error, match="unknown key 'plan.stars'"):
        voxgrasp.Planner(models, stars=2)
    with pytest.raises(voxgrasp.Error, match="not a shipped hand.*allegro_right"):
        voxgrasp.Planner(models, hand="shadow")
    with pytest.raises(voxgrasp.Error, match="prior"):
        planner.plan(depth_mm, camera, prior="flat")
    with pytest.raises(voxgrasp.Error, match="grasp_type"):
        planner.plan(depth_mm, camera, grasp_type="pinch")


def test_planning_releases_the_gil(planner, camera, depth_mm):
    # While one thread is inside the C++ planning call, this thread keeps running Python: some of
    # its clock readings fall between the call's start and end. Holding the GIL through the call
    # would make that impossible. A few plans in case one ends before this thread is scheduled.
    import time

    for _ in range(10):
        box = {}
        worker = threading.Thread(target=lambda: box.setdefault("plan", planner.plan(depth_mm, camera)))
        ticks = []
        worker.start()
        while worker.is_alive():
            ticks.append(time.monotonic())
        worker.join()
        t = box["plan"].timings
        if any(t["call_started"] < x < t["call_finished"] for x in ticks):
            return
    pytest.fail("no Python ran in another thread during 10 planning calls: the GIL is held while planning")


def test_one_planner_per_thread(models, camera, depth_mm, planner):
    expected = {g: planner.plan(depth_mm, camera, grasp_type=g).theta for g in ("side", "overhead")}
    results, errors = [], []

    def work(grasp_type):
        try:
            own = voxgrasp.Planner(models, **SETTINGS)
            results.append((grasp_type, [own.plan(depth_mm, camera, grasp_type=grasp_type).theta for _ in range(3)]))
        except Exception as e:  # reported below: an exception in a thread does not fail the test
            errors.append(e)

    threads = [threading.Thread(target=work, args=(g,)) for g in ("side", "overhead", "side")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert len(results) == len(threads)
    for g, thetas in results:
        for theta in thetas:
            np.testing.assert_array_equal(theta, expected[g])
