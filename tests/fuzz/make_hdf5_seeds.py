#!/usr/bin/env python3
"""Writes the seed inputs of fuzz_hdf5 (tests/fuzz/corpus/hdf5/): byte streams in the
layout hdf5_builder.h reads, describing three small valid snapshots (GADGET gas with
smoothing lengths, dark matter with Header/MassTable and double coordinates, AREPO-like
cells with masses and densities). Run from anywhere; overwrites the seeds."""
import os
import random
import struct

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus", "hdf5")
NAMES = {"Coordinates": 0, "Masses": 1, "SmoothingLength": 2, "Density": 3}
GROUPS = {"PartType0": 0, "PartType1": 1}
KINDS = {"contiguous": 0, "chunked": 1, "deflate": 2}
TYPES = {"f32": 0, "f64": 1}


def record(name, group, kind, etype, shape, payload):
    """op, type, rank, dims[0], dims[1] (mod 5), dims[2] (mod 3, + 1), values."""
    op = NAMES[name] | (GROUPS[group] << 3) | (KINDS[kind] << 5)
    dims = list(shape) + [0] * (3 - len(shape))
    return bytes([op, TYPES[etype], len(shape), dims[0], dims[1], 0]) + payload


def floats(fmt, values):
    return b"".join(struct.pack(fmt, v) for v in values)


def main():
    rng = random.Random(1)
    n = 8
    xyz = [rng.random() for _ in range(3 * n)]
    mass = [1 + rng.random() for _ in range(n)]
    hsml = [0.1 + 0.1 * rng.random() for _ in range(n)]
    rho = [1 + rng.random() for _ in range(n)]
    # first byte: reader options (fuzz_hdf5.c); second: builder flags
    seeds = {
        "gas_f32": bytes([0x00, 0x01])
        + record("Coordinates", "PartType0", "contiguous", "f32", (n, 3), floats("<f", xyz))
        + record("Masses", "PartType0", "contiguous", "f32", (n,), floats("<f", mass))
        + record("SmoothingLength", "PartType0", "chunked", "f32", (n,), floats("<f", hsml))
        + record("Density", "PartType0", "deflate", "f32", (n,), floats("<f", rho)),
        "dm_masstable": bytes([0x40, 0x0B]) + bytes([6, 1]) + floats("<d", [0, 2.5, 0, 0, 0, 0])
        + record("Coordinates", "PartType1", "contiguous", "f64", (n, 3), floats("<d", xyz)),
        "cells": bytes([0x20, 0x05])
        + record("Coordinates", "PartType0", "contiguous", "f32", (n, 3), floats("<f", xyz))
        + record("Masses", "PartType0", "contiguous", "f32", (n,), floats("<f", mass))
        + record("Density", "PartType0", "contiguous", "f32", (n,), floats("<f", rho)),
    }
    os.makedirs(OUT, exist_ok=True)
    for name, data in seeds.items():
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
