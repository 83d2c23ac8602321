"""A protein rendered as a Gaussian density, one colour per element (notebook
style: each "# %%" cell can be run in Jupyter, where rbfvol.display shows the
image inline).

    python3 examples/python/protein.py [--pdb FILE] [--output protein.png] [--size 800]

Without --pdb it loads adenylate kinase (adk_open.pdb, 3341 atoms) from the
MDAnalysisTests package. Needs: rbfvol (pip install ./python), MDAnalysis,
MDAnalysisTests, matplotlib."""
# %%
import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # writes files; no display needed
import matplotlib.pyplot as plt
import MDAnalysis as mda

import rbfvol

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--pdb", help="PDB file (default: MDAnalysisTests' adk_open.pdb)")
parser.add_argument("--output", default="protein.png", help="PNG written with matplotlib")
parser.add_argument("--size", type=int, default=800, help="image width and height in pixels")
args = parser.parse_args([] if "ipykernel" in sys.modules else None)

if args.pdb is None:
    from MDAnalysisTests.datafiles import PDB_small as pdb
else:
    pdb = args.pdb

# %% Atoms -> scene: one field per element, radii from the library's covalent table
universe = mda.Universe(pdb)
protein = universe.select_atoms("protein")
scene = rbfvol.from_mdanalysis(protein, radius="covalent", radius_scale=1.2)
print(f"{pdb}: {protein.n_atoms} atoms, elements {scene.field_names}")

# %% One transfer function per element: its Jmol colour, opacity rising with density;
# lit by a headlight (the field's gradient as the normal)
r = rbfvol.element_radius("C") * 1.2
tfs = [rbfvol.constant_color(rbfvol.element_color(sym), 0.05, 1.0, 0.0, 3.0 / r)
       for sym in scene.field_names]
camera = scene.camera(azimuth=35, elevation=20, fovy=35)
lit = {"lighting": True} if rbfvol.HAS_ANALYSIS else {}  # unlit with a library without shading
image, stats = scene.render(camera, tfs, args.size, args.size, dt=0.4 * r, sigma=2.5,
                            return_stats=True, **lit)
print(f"rendered {args.size} x {args.size} in {stats['ms']:.0f} ms ({stats['isa']})")

# %% Show (in Jupyter) and save with matplotlib
BACKGROUND = (0.02, 0.02, 0.03, 1.0)  # premultiplied RGBA the image is composited over
rgba = rbfvol.to_srgb8(image, background=BACKGROUND)
if "ipykernel" in sys.modules:
    rbfvol.display(image, background=BACKGROUND)
fig, ax = plt.subplots(figsize=(args.size / 100, args.size / 100), dpi=100)
fig.subplots_adjust(0, 0, 1, 1)
ax.imshow(rgba)
ax.set_axis_off()
fig.savefig(args.output, dpi=100)
print(f"wrote {args.output}")
