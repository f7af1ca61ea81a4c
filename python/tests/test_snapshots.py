"""The reference integrator's pictures of the bonds (examples/dem/snapshot.hpp),
opened with a real VTK reader (Debian's python3-vtk9): counts and fields,
and the clusters (union-find over intact bonds) checked against the bonds
the file holds and against the clusters CSV."""

import os
import subprocess
import tempfile
from collections import Counter

import numpy as np
import pytest

import bondlaw

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    assert reader.GetErrorCode() == 0, path
    return reader.GetOutput()


def test_vtk_snapshots_and_clusters():
    try:
        program = bondlaw.examples.program("cemented_triaxial")
    except FileNotFoundError:
        pytest.skip("examples not built")
    with tempfile.TemporaryDirectory() as out:
        log = subprocess.run([program, "--spheres", "60", "--contents", "3", "--shear-steps", "3000", "--strain",
                              "0.04", "--snapshots", "0,3", "--out", out], capture_output=True, text=True, check=True)
        bonds_formed = int(log.stderr.split(" bonds")[0].rsplit(" ", 1)[1])  # the progress: standard error
        histogram = bondlaw.examples.read_csv(os.path.join(out, "clusters_3pct.csv"))
        for strain in ("0", "3"):
            spheres = read(os.path.join(out, f"triaxial_3pct_at_{strain}pct_spheres.vtp"))
            bonds = read(os.path.join(out, f"triaxial_3pct_at_{strain}pct_bonds.vtp"))
            assert spheres.GetNumberOfPoints() == 60 and spheres.GetNumberOfVerts() == 60
            radius = vtk_to_numpy(spheres.GetPointData().GetArray("radius"))
            assert ((radius >= 0.8e-4) & (radius <= 1.2e-4)).all()
            assert spheres.GetPointData().GetArray("velocity").GetNumberOfComponents() == 3
            cluster = vtk_to_numpy(spheres.GetPointData().GetArray("cluster"))
            assert bonds.GetNumberOfLines() == bonds_formed
            data = bonds.GetCellData()
            intact = vtk_to_numpy(data.GetArray("intact")).astype(bool)
            kind = vtk_to_numpy(data.GetArray("kind"))
            assert set(np.unique(kind)) <= {1, 2}
            total = sum(vtk_to_numpy(data.GetArray(name)) for name in ("fs2", "fr2", "ft2"))
            assert np.allclose(vtk_to_numpy(data.GetArray("sum")), total, rtol=1e-5, atol=1e-6)
            assert (total[intact] < 1.0 + 1e-9).all()  # an intact bond is inside the envelope
            assert (total[~intact] == 0).all()
            fn = vtk_to_numpy(data.GetArray("fn"))
            assert ((fn[intact] >= 0) & (fn[intact] <= 1)).all()
            # The clusters: the connected components of the intact bonds, numbered by decreasing size.
            lines = vtk_to_numpy(bonds.GetLines().GetConnectivityArray()).reshape(-1, 2)
            parent = list(range(60))

            def root(i):
                while parent[i] != i:
                    i = parent[i]
                return i
            for (a, b), keep in zip(lines, intact):
                if keep:
                    parent[root(int(a))] = root(int(b))
            for (a, b), keep in zip(lines, intact):
                if keep:
                    assert cluster[a] == cluster[b]
            components = {}
            for i in range(60):
                components.setdefault(root(i), set()).add(i)
            assert len(set(cluster)) == len(components)
            sizes = Counter(cluster)
            assert [sizes[c] for c in sorted(sizes)] == sorted(sizes.values(), reverse=True)
            rows = histogram["axial_strain_percent"] == float(strain)
            assert dict(zip(histogram["cluster_size"][rows].astype(int), histogram["clusters"][rows].astype(int))) == \
                dict(Counter(Counter(cluster).values()))
        assert intact.sum() < bonds_formed  # bonds broke by 3 % strain
