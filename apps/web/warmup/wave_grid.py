"""Writes OUTDIR/0.obj ... 7.obj: a 9×9 grid of 128 triangles under a travelling wave."""
import math
import os
import sys

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
n = 9
for frame in range(8):
    with open(os.path.join(out, f"{frame}.obj"), "w") as obj:
        for i in range(n):
            for j in range(n):
                x, y = i / (n - 1), j / (n - 1)
                z = 0.15 * math.sin(2 * math.pi * (x + 0.1 * frame)) * math.cos(math.pi * y + 0.2 * frame)
                obj.write(f"v {x:.6f} {y:.6f} {z:.6f}\n")
        for i in range(n - 1):
            for j in range(n - 1):
                a = i * n + j + 1
                obj.write(f"f {a} {a + n} {a + 1}\nf {a + 1} {a + n} {a + n + 1}\n")
