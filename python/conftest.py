"""Each test module's temporary files (the FMUs fmpy unzips, the Dask workers' copies) in
a folder of its own, removed after the module: a whole run left about 180 unzipped FMUs
(3.4 GB) in the system's temporary folder before, and CI machines have run out of disk."""
import os
import shutil
import tempfile

import pytest


@pytest.fixture(scope="module", autouse=True)
def module_temporary_folder(tmp_path_factory):
    # pytest's own base folder first, in the system's (it is computed once, and must not
    # land in a folder removed after this module)
    tmp_path_factory.getbasetemp()
    saved = tempfile.tempdir, os.environ.get("TMPDIR")
    folder = tempfile.mkdtemp(prefix="srv-test-")
    tempfile.tempdir = folder
    os.environ["TMPDIR"] = folder  # for the processes a test starts
    yield folder
    tempfile.tempdir = saved[0]
    if saved[1] is None:
        os.environ.pop("TMPDIR", None)
    else:
        os.environ["TMPDIR"] = saved[1]
    shutil.rmtree(folder, ignore_errors=True)
