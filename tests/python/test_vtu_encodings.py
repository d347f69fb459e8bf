#!/usr/bin/python3
"""The three VTU encodings (output.vtu_format: ascii, raw, zlib) of one run, read back.

Usage (ctest): /usr/bin/python3 test_vtu_encodings.py <sectio binary> <source dir>

Runs examples/crosslinked_network/network.yaml (31 fibres, an interaction, 42 couplings) for 2
load steps and examples/short_range_limit (its self interaction's part is an empty piece) for
1, with the section surface on, once per encoding (OMP_NUM_THREADS=1: the three solves are the
same to the bit), then for every .vtu file of every step and part:
- VTK's own reader (vtkXMLUnstructuredGridReader, as ParaView reads them) loads it without
  an error or warning;
- points, connectivity, offsets, cell types, every point, cell and field array of the raw and
  the zlib file equal those of the ASCII file bit for bit (tolerance 0: the ASCII file has 17
  significant digits, which read back to the same double; the same names, types, shapes);
- binary files: byte_order LittleEndian, header_type UInt64, compressor
  vtkZLibDataCompressor for zlib only, the appended data start and every array offset at a
  multiple of 8 bytes;
- a second reader, sectio plot's without VTK (python/tools/sectio_plot.py,
  vtu_arrays_without_vtk: numpy + zlib, from the format as VTK documents it), gives the same
  arrays as VTK's reader bit for bit, for the ASCII and the binary files;
- sizes: raw below half of ASCII, zlib below raw.
And a bad value (--set output.vtu_format=binary) is refused with exit 2, the key path and
the allowed values. Exit status 0 on success, 1 with a message on failure.
"""
import os
import re
import subprocess
import sys
import tempfile


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def main():
    if len(sys.argv) != 3:
        fail("usage: test_vtu_encodings.py <sectio binary> <source dir>")
    sectio, source = sys.argv[1], sys.argv[2]
    try:
        import numpy as np
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError as e:
        fail(f"needs python3-vtk9 and python3-numpy: {e}")
    model = os.path.join(source, "examples", "crosslinked_network", "network.yaml")
    sys.path.insert(0, os.path.join(source, "python", "tools"))
    import sectio_plot  # its reader without VTK: numpy + zlib
    env = dict(os.environ, OMP_NUM_THREADS="1")
    messages = vtk.vtkStringOutputWindow()  # VTK's errors and warnings, collected
    vtk.vtkOutputWindow.SetInstance(messages)

    def read(path):
        r = vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(path)
        r.Update()
        said = messages.GetOutput()
        if said.strip():
            fail(f"VTK's reader on {path}:\n{said}")
        g = r.GetOutput()
        if g is None or g.GetPoints() is None:
            fail(f"VTK read no points from {path}")
        cells = g.GetCells()
        arrays = {"Points": vtk_to_numpy(g.GetPoints().GetData()),
                  "connectivity": vtk_to_numpy(cells.GetConnectivityArray()),
                  "offsets": vtk_to_numpy(cells.GetOffsetsArray()),
                  "types": vtk_to_numpy(g.GetCellTypesArray())}
        for kind, d in (("point", g.GetPointData()), ("cell", g.GetCellData()),
                        ("field", g.GetFieldData())):
            for i in range(d.GetNumberOfArrays()):
                arrays[kind + " " + d.GetArrayName(i)] = vtk_to_numpy(d.GetArray(i))
        return arrays

    def same(a, b):
        return (a.dtype == b.dtype and a.shape == b.shape
                and np.array_equal(np.ascontiguousarray(a).view(np.uint8),
                                   np.ascontiguousarray(b).view(np.uint8)))

    def check_model(name, model, steps, want, tmp):
        """Runs `model` once per encoding into tmp/<encoding> and compares every .vtu file:
        (arrays compared, largest array in bytes, empty pieces, {encoding: bytes})."""
        out = {}
        for enc in ("ascii", "raw", "zlib"):
            out[enc] = os.path.join(tmp, enc)
            run = subprocess.run([sectio, "run", model, "--out", out[enc], "-q",
                                  "--set", f"solver.load_steps={steps}",
                                  "--set", "output.surface=true",
                                  "--set", f"output.vtu_format={enc}"],
                                 capture_output=True, text=True, timeout=600, env=env)
            if run.returncode != 0:
                fail(f"sectio run ({enc}) exited with {run.returncode}\n{run.stdout}\n{run.stderr}")
        files = sorted(f for f in os.listdir(out["ascii"]) if f.endswith(".vtu"))
        parts = {re.sub(r"_\d+\.vtu$", "", f) for f in files}
        want = {"sectio_" + p for p in want}
        if parts != want:
            fail(f"{name}: parts {sorted(parts)}, expected {sorted(want)}")
        if len(files) != steps * len(want):
            fail(f"{name}: {len(files)} .vtu files for {steps} steps and {len(want)} parts")
        for enc in ("raw", "zlib"):
            if sorted(f for f in os.listdir(out[enc]) if f.endswith(".vtu")) != files:
                fail(f"the {enc} run wrote other files than the ascii run")

        compared, largest, empty = 0, 0, 0
        size = {enc: 0 for enc in out}
        for f in files:
            text = read(os.path.join(out["ascii"], f))
            empty += len(text["Points"]) == 0
            size["ascii"] += os.path.getsize(os.path.join(out["ascii"], f))
            for enc in ("raw", "zlib"):
                path = os.path.join(out[enc], f)
                size[enc] += os.path.getsize(path)
                head = open(path, "rb").read(400).decode(errors="replace")
                root = re.search(r"<VTKFile[^>]*>", head).group(0)
                for attr in ('byte_order="LittleEndian"', 'header_type="UInt64"'):
                    if attr not in root:
                        fail(f"{path}: no {attr} in {root}")
                if ('compressor="vtkZLibDataCompressor"' in root) != (enc == "zlib"):
                    fail(f"{path}: compressor attribute wrong for {enc}: {root}")
                data = open(path, "rb").read()
                start = data.index(b"_", data.index(b"<AppendedData encoding=\"raw\">")) + 1
                offsets = [int(o) for o in re.findall(rb'offset="(\d+)"', data[:start])]
                if start % 8 or any(o % 8 for o in offsets):
                    fail(f"{path}: appended data at byte {start}, offsets {offsets}: not 8-aligned")
                binary = read(path)
                if binary.keys() != text.keys():
                    fail(f"{path}: arrays {sorted(binary.keys() ^ text.keys())} differ from ascii")
                for key, a in text.items():
                    if not same(a, binary[key]):
                        fail(f"{path}: '{key}' differs from the ascii file "
                             f"({a.dtype}{a.shape} vs {binary[key].dtype}{binary[key].shape})")
                    largest = max(largest, a.nbytes)
                    compared += 1
            # the second reader (numpy + zlib), on the ASCII and the binary files
            for enc in ("ascii", "raw", "zlib"):
                path = os.path.join(out[enc], f)
                mine = sectio_plot.vtu_arrays_without_vtk(path)
                if mine.keys() != text.keys():
                    fail(f"{path}: the second reader's arrays "
                         f"{sorted(mine.keys() ^ text.keys())} differ from VTK's")
                for key, a in mine.items():
                    # (VTK's cell array holds the offsets with a leading 0)
                    b = text[key][1:] if key == "offsets" else text[key]
                    if not same(a, b):
                        fail(f"{path}: the second reader's '{key}' differs from VTK's")
                    compared += 1
        return len(files), compared, largest, empty, size

    with tempfile.TemporaryDirectory(prefix="sectio_vtu_enc_") as tmp:
        # short_range_limit: a self interaction within a range has no integration points, so
        # its interaction part is an empty piece (zero-length arrays).
        srl = os.path.join(tmp, "short_range_limit.yaml")
        with open(os.path.join(source, "examples", "short_range_limit",
                               "short_range_limit.yaml")) as f:
            open(srl, "w").write(f.read() + "output: {vtu: true}\n")
        cases = [("network", model, 2, ("curve", "nodes", "gauss", "interaction", "couplings",
                                         "surface")),
                 ("short_range_limit", srl, 1, ("curve", "nodes", "gauss", "interaction",
                                                 "surface"))]
        files, compared, largest, empty = 0, 0, 0, 0
        size = {enc: 0 for enc in ("ascii", "raw", "zlib")}
        for name, path, steps, want in cases:
            n = check_model(name, path, steps, want, os.path.join(tmp, name))
            files, compared, largest = files + n[0], compared + n[1], max(largest, n[2])
            empty += n[3]
            for enc in size:
                size[enc] += n[4][enc]
        if empty != 1:
            fail(f"{empty} empty pieces, expected 1 (short_range_limit's interaction part)")
        if not size["raw"] < 0.5 * size["ascii"] or not size["zlib"] < size["raw"]:
            fail(f"sizes ascii {size['ascii']}, raw {size['raw']}, zlib {size['zlib']} bytes")
        bad = subprocess.run([sectio, "run", model, "--out", os.path.join(tmp, "bad"),
                              "--set", "output.vtu_format=binary"],
                             capture_output=True, text=True, timeout=120, env=env)
        if bad.returncode != 2 or "output.vtu_format: unknown value 'binary'" not in bad.stderr \
                or "expected one of zlib, raw, ascii" not in bad.stderr:
            fail(f"vtu_format binary: exit {bad.returncode}\n{bad.stderr}")
        print(f"OK: {files} files x 2 binary encodings, {compared} arrays bit for bit "
              f"(largest {largest} bytes, {empty} empty piece); sizes ascii {size['ascii']}, "
              f"raw {size['raw']} ({size['raw'] / size['ascii']:.3f}), zlib {size['zlib']} "
              f"({size['zlib'] / size['ascii']:.3f}) bytes")
    return 0


if __name__ == "__main__":
    sys.exit(main())
