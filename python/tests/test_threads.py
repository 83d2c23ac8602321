"""Renders release the GIL: two renders in two Python threads run at the same
time. Each render reports when the GIL was released and re-acquired (the C work,
on the clock of time.monotonic()); with the GIL held those intervals could not
overlap, since a thread needs the GIL to enter its render. Asserts the overlap,
not any speed."""
import threading
import time

import numpy as np

import rbfvol


def test_two_renders_in_two_threads_overlap():
    rng = np.random.default_rng(5)
    scene = rbfvol.Scene(rng.random((60000, 3)), radii=0.01)
    cam = scene.camera()
    # the colour range from the data (Scene.auto_range) is sampled once and cached
    # before the threads start, so both threads go straight to their renders
    scene.auto_range(cam, 256, 256)
    barrier = threading.Barrier(2)
    stats = [None, None]
    images = [None, None]

    def work(k):
        barrier.wait()
        images[k], stats[k] = scene.render(cam, "viridis", 256, 256, threads=1, return_stats=True)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    a, b = stats
    overlap = min(a["nogil_end"], b["nogil_end"]) - max(a["nogil_start"], b["nogil_start"])
    assert overlap > 0, (a, b)
    assert np.array_equal(images[0], images[1])  # same scene, same image


def test_python_runs_while_a_frame_renders():
    rng = np.random.default_rng(6)
    scene = rbfvol.Scene(rng.random((60000, 3)), radii=0.01)
    done = []
    t = threading.Thread(target=lambda: done.append(
        scene.render(width=256, height=256, threads=1, return_stats=True)[1]))
    ticks = []
    t.start()
    while t.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    t.join()
    st = done[0]
    inside = [x for x in ticks if st["nogil_start"] < x < st["nogil_end"]]
    assert inside, "the main thread never ran while the frame rendered"
