"""
Atomic writes, and a killed writer's temporary swept
====================================================

Every output is written to a temporary beside its place and renamed into place when complete
(:mod:`hairvtk.io.atomic`), so a failed or killed write leaves the old file or nothing.
Ctrl-C (exit status 130) and SIGTERM (143) remove the temporary on the way out; a process
killed outright (``kill -9``) cannot, and its hidden ``.NAME.hairvtk-PID-XXXXXXXX.tmp`` stays
until the next atomic write into the same folder sweeps it, once its owner is gone. Here a
real writer is killed half-way, and the next export sweeps what it left.
"""

import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

import hairvtk

folder = Path(tempfile.mkdtemp())
writer = subprocess.Popen(
    [sys.executable, "-c",
     "import sys, time\n"
     "from hairvtk.io.atomic import atomic_path\n"
     "with atomic_path(sys.argv[1]) as tmp:\n"
     "    tmp.write_bytes(b'half a groom')\n"
     "    print(tmp.name, flush=True)\n"
     "    time.sleep(600)\n", str(folder / "groom.hair")],
    stdout=subprocess.PIPE, text=True)
print("writing to", writer.stdout.readline().strip())
os.kill(writer.pid, signal.SIGKILL)                  # kill -9: nothing can run in it
writer.wait()
left = sorted(p.name for p in folder.iterdir())
print("after kill -9:", left)

groom = hairvtk.grow(clusters=3, strands_per_cluster=4, parts=4)
hairvtk.io.export(groom, folder / "other.hair")      # the next atomic write into the folder
after = sorted(p.name for p in folder.iterdir())
print("after the next write:", after)
assert not any(name.startswith(".groom.hair.hairvtk-") for name in after)

fig, ax = plt.subplots(figsize=(7, 2.4))
ax.axis("off")
lines = ["a writer killed half-way (kill -9) leaves:"] + [f"    {name}" for name in left]
lines += ["", "the next atomic write into the folder leaves:"] + [f"    {name}" for name in after]
ax.text(0, 1, "\n".join(lines), va="top", family="monospace", fontsize=9)
plt.show()
