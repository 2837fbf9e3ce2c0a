# SPDX-License-Identifier: MIT
# The documented install into a virtual environment works offline:
#   python3 -m venv v && cmake --install build --component python --prefix v
import subprocess
import sys


def test_install_into_a_virtual_environment(build, tmp_path):
    venv = tmp_path / "v"
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--without-pip", str(venv)], check=True)
    subprocess.run(
        ["cmake", "--install", str(build), "--component", "python", "--prefix", str(venv)],
        check=True,
        capture_output=True,
    )
    r = subprocess.run(
        [str(venv / "bin/python"), "-c",
         "import araplus, sys; p = araplus.read('A Size[1,2][3,4]'); "
         "print(araplus.__file__.startswith(sys.prefix), araplus.check(p).to_dict()['consistent'])"],
        capture_output=True, text=True, env={"PATH": "/usr/bin:/bin"},
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["True", "True"]
