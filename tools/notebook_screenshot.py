"""The README's picture of motes in JupyterLab (docs/images/notebook.png): a notebook that
runs ``sponge`` and shows ``run.view()``, opened and run in JupyterLab in headless
chromium, the viewer at frame 36 (the wet front half-way down the sponge).

Usage (needs the notebook extra and Debian's chromium, as tests/app/test_jupyterlab.py)::

    python tools/notebook_screenshot.py docs/images/notebook.png
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import nbformat

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from tests.headless import KERNEL_IDLE, chromium, jupyterlab, wait_for

FRAME = 36
CELLS = [("markdown", "# Water soaking into a sponge\n\nThe lecture's last slide, simulated: "
                      "SPH water poured onto a porous sponge."),
         ("code", 'import motes\n\nrun = motes.run("sponge", frames=75, movie="none")\n'
                  "run.view(height=520)")]


def main(path: Path) -> None:
    with tempfile.TemporaryDirectory() as scratch:
        root = Path(scratch) / "root"
        root.mkdir()
        book = nbformat.v4.new_notebook()
        book.metadata = {"kernelspec": {"name": "python3", "display_name": "Python 3",
                                        "language": "python"}}
        book.cells = [nbformat.v4.new_markdown_cell(text) if kind == "markdown"
                      else nbformat.v4.new_code_cell(text) for kind, text in CELLS]
        nbformat.write(book, root / "sponge.ipynb")
        with jupyterlab(root, Path(scratch) / "jupyter", "shot") as url:
            browsers = chromium(1280, 860)
            page = next(browsers)
            page.get(f"{url}/lab/tree/sponge.ipynb?token=shot")
            wait_for(page, KERNEL_IDLE, timeout=60)
            page.execute_script("window.jupyterapp.commands.execute('application:toggle-left-area')")
            page.execute_script("window.jupyterapp.commands.execute('notebook:run-all-cells')")
            frame = wait_for(page, "return document.querySelector('.jp-OutputArea-output iframe')",
                             timeout=300)
            page.switch_to.frame(frame)
            wait_for(page, "return window.motesViewer && window.motesViewer.ready")
            # The frame, larger points, and a few wheel steps closer.
            page.execute_script(f"""
                const s = document.getElementById('frame'); s.value = {FRAME};
                s.dispatchEvent(new Event('input'));
                const z = document.getElementById('size'); z.value = z.max * 0.4;
                z.dispatchEvent(new Event('input'));
                const c = document.getElementById('canvas');
                for (let k = 0; k < 4; k++)
                    c.dispatchEvent(new WheelEvent('wheel', {{deltaY: -150}}));""")
            wait_for(page, f"return window.motesViewer.data.index === {FRAME}")
            time.sleep(1.0)
            page.switch_to.default_content()
            page.execute_script("document.querySelector('.jp-OutputArea-output iframe')"
                                ".scrollIntoView({block: 'end'})")
            time.sleep(0.5)
            page.save_screenshot(str(path))
            next(browsers, None)  # quit the browser


if __name__ == "__main__":
    main(Path(sys.argv[1]))
