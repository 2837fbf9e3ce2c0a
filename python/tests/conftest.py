# SPDX-License-Identifier: MIT
# The paths the Python tests need: the `ara` binary, bench/write-scene, the
# source tree (examples, the reader's tests). Given by ctest (tests/CMakeLists.txt).
import os
import pathlib

import pytest


def pytest_addoption(parser):
    parser.addoption("--ara", required=True)
    parser.addoption("--write-scene", default="")
    parser.addoption("--source", required=True)
    parser.addoption("--build", required=True)


@pytest.fixture(scope="session")
def ara(request):
    return os.path.abspath(request.config.getoption("--ara"))


@pytest.fixture(scope="session")
def write_scene(request):
    path = request.config.getoption("--write-scene")
    if not path or not os.path.exists(path):
        pytest.skip("bench/write-scene is not built (ARAPLUS_BENCH=OFF)")
    return path


@pytest.fixture(scope="session")
def source(request):
    return pathlib.Path(request.config.getoption("--source"))


@pytest.fixture(scope="session")
def build(request):
    return pathlib.Path(request.config.getoption("--build"))


def pytest_configure(config):
    os.environ["ARAPLUS_SOURCE"] = config.getoption("--source")
