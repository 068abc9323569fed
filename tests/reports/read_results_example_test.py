#!/usr/bin/env python3
"""ctest driver for scripts/read-results-example.py.

  read_results_example_test.py doc SOURCE_DIR
      docs/results-layout.md quotes the script verbatim (needs nothing but Python).
  read_results_example_test.py run SOURCE_DIR INTERLOCK WORK_DIR
      runs the analytic sweep example (configs/examples/analytic_sweep.json: 5 x 5 grid over
      the Rosenbrock valley, best at x0 = x1 = 1, value 0) into WORK_DIR and the script on its
      results.h5; exit 77 (ctest SKIP_RETURN_CODE) when no interpreter (this one, else
      /usr/bin/python3) imports h5py and pandas.
"""
import os
import shutil
import subprocess
import sys


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check_doc(source):
    with open(os.path.join(source, "scripts", "read-results-example.py"), encoding="utf-8") as f:
        script = f.read()
    with open(os.path.join(source, "docs", "results-layout.md"), encoding="utf-8") as f:
        doc = f.read()
    if "```python\n" + script + "```\n" not in doc:
        fail("docs/results-layout.md does not quote scripts/read-results-example.py verbatim "
             "in a ```python block")


def reader_python():
    """An interpreter that imports h5py and pandas: this one, else Debian's (python3-h5py and
    python3-pandas install for /usr/bin/python3, which a pyenv or venv python does not see)."""
    for python in (sys.executable, "/usr/bin/python3"):
        if python and os.path.exists(python) and subprocess.run(
                [python, "-c", "import h5py, pandas"], capture_output=True).returncode == 0:
            return python
    return None


def check_run(source, interlock, work):
    python = reader_python()
    if python is None:
        print("SKIP: h5py or pandas is not importable (install python3-h5py and python3-pandas)")
        sys.exit(77)
    shutil.rmtree(work, ignore_errors=True)
    config = os.path.join(source, "configs", "examples", "analytic_sweep.json")
    subprocess.run([interlock, "run", config, "--out", work, "--quiet"], check=True)
    out = subprocess.run([python, os.path.join(source, "scripts", "read-results-example.py"),
                          os.path.join(work, "results.h5")],
                         check=True, capture_output=True, text=True).stdout
    print(out)
    # The grid's best point: evaluation 17 of the 5 x 5 grid is (1, 1), where Rosenbrock is 0.
    lines = {line.split()[0]: line.split()[-1] for line in out.splitlines()[1:]
             if len(line.split()) == 2}
    if not out.startswith("best design (evaluation "):
        fail("no best design line")
    for name, value in (("x0", 1.0), ("x1", 1.0), ("objective", 0.0), ("value", 0.0)):
        if name not in lines or float(lines[name]) != value:
            fail("%s is %s, expected %s" % (name, lines.get(name), value))
    if "replicate 0: no rut curve" not in out:
        fail("the replicate line is missing")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "doc":
        check_doc(sys.argv[2])
    elif len(sys.argv) == 5 and sys.argv[1] == "run":
        check_run(*sys.argv[2:])
    else:
        print(__doc__)
        sys.exit(2)
