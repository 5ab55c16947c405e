"""A growing, dividing tissue with a chemoattractant, written as CompuCell3D users write it: the
model (types, J, volume, a field with secretion and chemotaxis) as data, and the behaviour as a
Python steppable between steps — every 10 MCS each Dividing cell's target volume grows and a
cell of 50 sites or more divides along its minor axis; the Quiescent cells secrete an attractant
the Dividing ones climb. Writes tissue.png (three frames and the cell count) to OUT_DIR.

usage: python3 examples/python/growing_tissue.py OUT_DIR [--mcs 1500]
(after the README's build, `import cellpotts` finds the module of build/python).
"""
import argparse
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402

import cellpotts  # noqa: E402

MODEL = {
    "model": {"name": "growing-tissue-chemoattractant"},
    "potts": {"dimensions": [100, 100], "temperature": 10, "copy_order": 2, "seed": 1},
    "cell_types": [
        {"name": "Dividing", "volume": {"target": 25, "lambda": 2}, "connected": True},
        {"name": "Quiescent", "volume": {"target": 25, "lambda": 2}},
    ],
    "contact": {"order": 2, "energies": [["Medium", "Dividing", 16], ["Medium", "Quiescent", 16], ["Dividing", "Dividing", 4],
                                         ["Quiescent", "Quiescent", 16], ["Dividing", "Quiescent", 11]]},
    "field": {"name": "attractant", "diffusion": 0.5, "decay": 0.002,
              "secretion": [{"type": "Quiescent", "rate": 0.2}],
              "chemotaxis": [{"type": "Dividing", "lambda": 20, "towards": ["Medium"]}]},
    "initializers": [{"kind": "blob", "radius": 15, "width": 5, "types": ["Dividing", "Quiescent"]}],
}


def grow_and_divide(m):
    """CompuCell3D's growth + MitosisSteppable, every 10 MCS."""
    c = m.cells()
    for label, typ, lam, target in zip(c["label"].tolist(), c["type"], c["lambda_volume"].tolist(), c["target_volume"].tolist()):
        if typ == "Dividing":
            m.set_volume(label, lam, target + 0.5)  # 0.05 site per MCS
    c = m.cells()
    for label, typ, volume in zip(c["label"].tolist(), c["type"], c["volume"].tolist()):
        if typ == "Dividing" and volume >= 50:
            m.divide(label, "minor")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out")
    parser.add_argument("--mcs", type=int, default=1500)
    a = parser.parse_args()
    os.makedirs(a.out, exist_ok=True)
    m = cellpotts.Model.from_dict(MODEL)
    frames, counts = [], []
    for part in range(3):
        m.run(a.mcs // 3, (10, grow_and_divide), (10, lambda mm: counts.append((mm.mcs, mm.cell_count))))
        frames.append((m.mcs, m.render(scale=3, legend=False)))
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.2))
    for ax, (t, img) in zip(axes, frames):
        ax.imshow(img)
        ax.set_title(f"MCS {t}")
        ax.axis("off")
    axes[3].plot([t for t, _ in counts], [n for _, n in counts])
    axes[3].set_xlabel("MCS")
    axes[3].set_ylabel("cells")
    axes[3].set_title("cell count")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "tissue.png"), dpi=100)
    first, last = counts[0][1], counts[-1][1]
    print(f"{a.mcs} MCS: {first} -> {last} cells; attractant total {m.field.sum():.1f}; {os.path.join(a.out, 'tissue.png')}")


if __name__ == "__main__":
    main()
