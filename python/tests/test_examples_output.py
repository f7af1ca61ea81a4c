"""The example programs' outputs as Python reads them: contents that differ
only in the second decimal keep results of their own, and the output of a
run that did not finish is refused."""
import os
import signal
import subprocess
import time

import pytest

import bondlaw
import bondlaw.examples


def program_or_skip():
    try:
        return bondlaw.examples.program("cemented_triaxial")
    except FileNotFoundError:
        pytest.skip("examples not built")


def test_near_contents_keep_results_of_their_own():
    program_or_skip()
    result = bondlaw.examples.triaxial(spheres=20, contents=[1, 1.04], shear_steps=200, strain=0.01, progress=False)
    assert set(result) == {"log", 1.0, 1.04}
    assert result[1.0]["peak_q_kPa"] != result[1.04]["peak_q_kPa"]
    with pytest.raises(RuntimeError, match="given twice"):
        bondlaw.examples.triaxial(spheres=20, contents=[1, 1], shear_steps=20, progress=False)


def test_the_output_of_an_interrupted_run_is_refused(tmp_path):
    exe = program_or_skip()
    out = tmp_path / "interrupted"
    child = subprocess.Popen([exe, "--spheres", "100", "--contents", "0", "--shear-steps", "100000000",
                              "--out", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / "triaxial_0pct.csv.partial").exists() and time.time() < deadline:
        time.sleep(0.1)
    child.send_signal(signal.SIGTERM)
    _, error = child.communicate(timeout=60)
    assert child.returncode == -signal.SIGTERM  # ended by the signal, after closing its outputs
    assert "interrupted by SIGTERM" in error
    with pytest.raises(bondlaw.examples.IncompleteOutput, match="triaxial_0pct.csv.partial"):
        bondlaw.examples.read_triaxial(str(out))
    for name in os.listdir(out):  # the curve's and summary.csv's partial files
        if name.endswith(".partial"):
            os.remove(out / name)
    with pytest.raises(bondlaw.examples.IncompleteOutput, match="no summary.csv"):
        bondlaw.examples.read_triaxial(str(out))
