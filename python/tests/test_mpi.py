"""rbfvol.mpi: an mpi4py communicator's ranks render one scene (run under
mpirun at 1, 2, 3 ranks); rank 0's image against Scene.render of the whole
scene in one process, and errors raised on every rank."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import rbfvol.mpi
from conftest import need

HERE = Path(__file__).parent
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_btl_vader_single_copy_mechanism="none", OMPI_MCA_rmaps_base_oversubscribe="1")


def test_binding_is_built():
    need(rbfvol.mpi.available, "rbfvol was built without MPI (install mpi4py, reinstall)")


@pytest.mark.parametrize("ranks", [1, 2, 3])
def test_ranks_render_the_single_process_image(tmp_path, ranks):
    need(rbfvol.mpi.available, "rbfvol was built without MPI (install mpi4py, reinstall)")
    mpirun = shutil.which("mpirun")
    need(mpirun is not None, "mpirun is not installed (tools/scripts/setup.sh installs Open MPI)")
    out = tmp_path / "verdict.json"
    subprocess.run([mpirun, "-np", str(ranks), "--oversubscribe", sys.executable,
                    str(HERE / "mpi" / "render_over_ranks.py"), str(out)],
                   check=True, env=ENV, timeout=300, cwd=HERE)
    everyone = json.loads(out.read_text())
    assert len(everyone) == ranks
    r0 = everyone[0]
    assert r0["peak_alpha"] > 0.5  # a scene that shows
    # the exactness contract at alpha_ext = 1: equal to float rounding
    assert r0["reduce"] <= 1e-5 and r0["reduce_scatter"] <= 1e-5, r0
    for k, o in enumerate(everyone[1:], 1):
        assert o["reduce_none"] and o["reduce_scatter_none"], k  # the image is on root only
    for o in everyone:
        assert o["nan"][0] == "RBF_ERR_NON_FINITE" or o["nan"][0].startswith("RBF_ERR"), o["nan"]
        assert f"rank {ranks - 1}:" in o["nan"][1], o["nan"]
        if ranks > 1:
            assert "camera" in o["camera"][1], o["camera"]
    assert len({tuple(o["nan"]) for o in everyone}) == 1  # the same error everywhere


def test_arguments_are_checked():
    need(rbfvol.mpi.available, "rbfvol was built without MPI (install mpi4py, reinstall)")
    from mpi4py import MPI
    tf = rbfvol.colormap("viridis", 0, 1, 0, 1)
    with pytest.raises(TypeError, match="communicator"):
        rbfvol.mpi.render("world", [[0, 0, 0]], transfer_functions=tf)
    with pytest.raises(TypeError, match="colormap"):
        rbfvol.mpi.render(MPI.COMM_SELF, [[0, 0, 0]], transfer_functions="viridis")
    with pytest.raises(ValueError, match="compositor"):
        rbfvol.mpi.render(MPI.COMM_SELF, [[0, 0, 0]], transfer_functions=tf, compositor="x")
