"""Layout rules of the design card: namespaced kernels/viz, no ti.init at import."""

import importlib.util
import subprocess
import sys


def test_no_top_level_kernels_or_viz_module():
    code = "import importlib.util as u, sys; sys.path = [p for p in sys.path if p not in ('', '.')]; " \
        "print(u.find_spec('kernels'), u.find_spec('viz'))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/", check=True)
    assert out.stdout.strip() == "None None"


def test_kernels_and_viz_live_in_the_package():
    assert importlib.util.find_spec("tcontact.kernels") is not None
    assert importlib.util.find_spec("tcontact.viz") is not None


def test_import_does_not_initialise_taichi():
    code = (
        "import tcontact, tcontact.kernels.projection, tcontact.normal.grid; "
        "import taichi.lang.impl as impl; from tcontact import backend; "
        "print(backend.current_arch(), impl.get_runtime().prog is None)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/", check=True)
    assert out.stdout.split()[-2:] == ["None", "True"]
