"""The documentation's code: the guide's snippets run, the gallery reads in order.

The HTML itself is checked after the Sphinx build by ``docs/check_html.py``
(run by CI); its checks are tested here on a small hand-written site.
"""

import ast
import importlib.util
import re
import sys
import textwrap
import warnings
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
EXAMPLES = ROOT / "examples"
GUIDE_PAGES = sorted((DOCS / "user_guide").glob("*.rst"))


def python_blocks(text):
    """The bodies of the ``.. code-block:: python`` directives of an rst text."""
    blocks, lines = [], text.splitlines()
    for k, line in enumerate(lines):
        if line.strip() != ".. code-block:: python":
            continue
        indent = len(line) - len(line.lstrip())
        body = []
        for following in lines[k + 1 :]:
            if following.strip() and len(following) - len(following.lstrip()) <= indent:
                break
            body.append(following)
        blocks.append(textwrap.dedent("\n".join(body)).strip("\n"))
    return blocks


def markdown_block(text, heading):
    """The first ```python block after a ``## heading`` of a Markdown text."""
    section = text.split(f"## {heading}\n", 1)[1]
    return section.split("```python\n", 1)[1].split("```", 1)[0].strip("\n")


def run_blocks(blocks, where):
    """Run the blocks one after another in one namespace, as a reader would."""
    namespace = {"__name__": "__docs__"}
    for block in blocks:
        exec(compile(block, where, "exec"), namespace)
    return namespace


@pytest.fixture
def in_tmp_path(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib").use("Agg")
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.filterwarnings("ignore::UserWarning")
@pytest.mark.parametrize("page", GUIDE_PAGES, ids=lambda page: page.stem)
def test_every_guide_snippet_runs(page, in_tmp_path, capsys):
    blocks = python_blocks(page.read_text())
    if not blocks:
        pytest.skip(f"{page.name} has no Python snippet")
    run_blocks(blocks, str(page))
    assert capsys.readouterr().out.strip(), f"the snippets of {page.name} print nothing to read"


def test_snippets_are_found():
    blocks = python_blocks((DOCS / "user_guide" / "segmentation.rst").read_text())
    assert len(blocks) == 2 and blocks[0].startswith("import numpy as np")
    assert all("\n    " not in block.split("\n", 1)[0] for block in blocks)


@pytest.mark.filterwarnings("ignore::UserWarning")
def test_the_landing_page_quickstart_is_the_readme_ten_lines_and_runs(capsys):
    quickstart = python_blocks((DOCS / "index.rst").read_text())
    ten_lines = markdown_block((ROOT / "README.md").read_text(), "Ten lines")
    assert quickstart[0] == ten_lines
    assert len([line for line in ten_lines.splitlines() if line.strip()]) <= 10
    run_blocks(quickstart[:1], "docs/index.rst")
    links = ast.literal_eval(capsys.readouterr().out.strip().splitlines()[-1])
    assert len(links) == 9 and {kind for _, _, kind in links} <= {"joint", "axis"}


def test_the_landing_page_shows_the_setup_commands():
    index = (DOCS / "index.rst").read_text()
    assert "pip install . && python -m skchain" in index
    assert 'pip install ".[tests]" && python -m pytest' in index
    assert "images/demo.png" in index and (DOCS / "images" / "demo.png").is_file()


@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("plot_*.py")), ids=lambda p: p.stem)
def test_examples_read_in_order(example):
    source = example.read_text()
    # A cell marker inside a block makes sphinx-gallery show every figure
    # first and the text as comments of one code block.
    indented = [n for n, line in enumerate(source.splitlines(), 1) if re.match(r"\s+# %%", line)]
    assert not indented, f"{example.name}: indented '# %%' on lines {indented}"
    tree = ast.parse(source)
    private = [
        node.module
        for node in ast.walk(tree)
        if isinstance(node, ast.ImportFrom) and node.module and "._" in f".{node.module}"
    ]
    assert not private, f"{example.name} imports private modules {private}"
    assert ast.get_docstring(tree).splitlines()[1].startswith("===")


def test_the_gallery_order_names_every_example():
    sys.path.insert(0, str(DOCS / "_ext"))
    try:
        import gallery
    finally:
        sys.path.remove(str(DOCS / "_ext"))
    names = sorted(path.name for path in EXAMPLES.glob("plot_*.py"))
    assert sorted(gallery.PAPER_ORDER) == names
    key = gallery.PaperOrder(str(EXAMPLES))
    assert sorted(names, key=key)[:3] == [
        "plot_segment_rigid_motions.py",
        "plot_motion_subspaces.py",
        "plot_human_chain.py",
    ]


def _load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def check_html():
    return _load(DOCS / "check_html.py", "check_html")


def _site(
    root,
    *,
    index='<img src="_images/demo.png"><pre>pip install . &amp;&amp; python -m skchain</pre>',
    class_page=None,
    extra=None,
):
    (root / "generated").mkdir(parents=True)
    (root / "auto_examples").mkdir()
    (root / "index.html").write_text(index)
    (root / "generated" / "skchain.Thing.html").write_text(
        class_page
        if class_page is not None
        else (
            '<dl class="py class"><dt id="skchain.Thing"></dt></dl>'
            '<dl class="py method"><dt id="skchain.Thing.fit"></dt><dd><p>Fit.</p></dd></dl>'
            '<div class="sphx-glr-thumbcontainer"><a href="../auto_examples/plot_a.html">a</a></div>'
        )
    )
    (root / "auto_examples" / "plot_a.html").write_text("<p>an example</p>")
    for name, text in (extra or {}).items():
        (root / name).write_text(text)
    return root


def test_the_html_check_passes_a_good_site(check_html, tmp_path):
    assert check_html.problems(_site(tmp_path), {"skchain.Thing": ["fit"]}) == []


@pytest.mark.parametrize(
    "case, expected",
    [
        ({"index": "<p>no picture</p>"}, "index.html has no image"),
        ({"index": "<img src='a.png'>"}, "index.html does not show"),
        (
            {"class_page": '<dl class="py class"><dt id="skchain.Thing"></dt></dl>'},
            "does not document its methods ['fit']",
        ),
        ({"class_page": '<dl class="py method"><dt id="skchain.Thing.fit"></dt></dl>'}, "links no example"),
        ({"extra": {"page.html": "see /work/wt-docs/skchain/x.py"}}, "page.html shows a build-machine path"),
        (
            {"extra": {"other.html": "/usr/lib/python3/site-packages/y"}},
            "other.html shows a build-machine path",
        ),
    ],
)
def test_the_html_check_names_each_problem(check_html, tmp_path, case, expected):
    found = check_html.problems(_site(tmp_path, **case), {"skchain.Thing": ["fit"]})
    assert any(expected in problem for problem in found), found


def test_the_html_check_lists_the_public_classes_and_methods(check_html):
    methods = check_html.public_methods()
    assert {"fit", "predict", "score", "transform", "subspace_distances"} <= set(
        methods["skchain.LocalSubspaceClustering"]
    )
    assert "fit" in methods["skchain.KinematicChainEstimator"]
    assert "observed_share" in methods["skchain.missing.GappyTrajectories"]


def _rows(values, columns):
    return np.array([[value, *columns(value)] for value in values], dtype=float)


def test_the_robustness_benchmark_writes_its_table_and_figures(tmp_path):
    pytest.importorskip("matplotlib")
    robustness = _load(ROOT / "benchmarks" / "robustness.py", "robustness")
    noise = _rows((0.0, 0.01), lambda v: (0.01 + v, np.nan, 1.0 - 10 * v))
    outliers = _rows((0.0, 0.1), lambda v: (0.02, np.nan if v == 0 else 0.99, 1.0))
    missing = _rows((0.0, 0.3), lambda v: (0.01, np.nan, 0.75))
    robustness.write_outputs({"noise": noise, "outliers": outliers, "missing": missing}, tmp_path, seeds=3)
    for sweep, expected in (("noise", "0.90"), ("outliers", "99.0%"), ("missing", "0.75")):
        table = (tmp_path / f"robustness_{sweep}.rst").read_text()
        assert "3 scenes per point" in table and expected in table
        assert f".. image:: /benchmarks/generated/robustness_{sweep}.png" in table
        assert (tmp_path / f"robustness_{sweep}.png").stat().st_size > 10_000
    assert "1 (6.4 px)" in (tmp_path / "robustness_noise.rst").read_text()


def test_the_scaling_benchmark_writes_its_table_and_figure(tmp_path):
    pytest.importorskip("matplotlib")
    scaling = _load(ROOT / "benchmarks" / "scaling.py", "scaling")
    rows = [
        dict(size=1000, seconds=6.3, peak=115.0, error=0.006, exact=True, shares=(0.9, 0.05, 0.05)),
        dict(size=10000, seconds=9.1, peak=221.0, error=0.0007, exact=True, shares=(0.7, 0.15, 0.15)),
    ]
    scaling.write_growth(rows, tmp_path, n_jobs=None)
    table = (tmp_path / "scaling.rst").read_text()
    assert "10,000" in table and "9.1" in table and "221" in table
    assert (tmp_path / "scaling_time.png").stat().st_size > 10_000
    assert (tmp_path / "scaling_memory.png").stat().st_size > 10_000
    assert "grow as P^" in table


def test_the_missing_data_benchmark_measures_the_affine_fit_and_writes_its_table(tmp_path):
    missing = _load(ROOT / "benchmarks" / "missing.py", "missing_benchmark")
    from skchain.datasets import make_rigid_motions

    # Rigid motions under an affine camera fit their subspaces to the noise.
    X, labels = make_rigid_motions(3, n_points=40, n_frames=20, noise=1.0, random_state=0)
    X[:10, :8] = np.nan  # born in frame 5
    rms = missing.affine_fit_rms(X, labels)
    assert len(rms) == 3 and all(0.8 < r < 1.2 for r in rms)
    assert all(0.5 < r < 1.5 for r in missing.affine_fit_rms(X, labels, n_frames=5))
    row = dict(
        clip="Seq001_Clip01", half="tuning", frames=20, tracks=300, missing=0.3, k=2,
        lsa=0.125, unlabeled=0.01, lsa_window=0.0625, unlabeled_window=0.0, auto=8, amc=0.25,
        affine=2.5, affine_5=0.5,
    )  # fmt: skip
    missing._write_kt3dmoseg_table(tmp_path, [row], [("all", [row])])
    table = (tmp_path / "kt3dmoseg.rst").read_text()
    assert "Seq001_Clip01" in table and "12.5%" in table and "2.50" in table and "mean, all" in table
    assert "LSA-w" in table and "6.2%" in table and "1 of 1" in table


def test_the_readme_examples_print_what_the_readme_says(in_tmp_path, capsys):
    readme = (ROOT / "README.md").read_text()
    blocks = [block.split("```", 1)[0].strip("\n") for block in readme.split("```python\n")[1:]]
    assert len(blocks) == 3  # your own tracks, ten lines, the Pipeline
    printed = []
    namespace = {"__name__": "__docs__"}
    for block in blocks:
        with warnings.catch_warnings():
            warnings.simplefilter("error", UserWarning)  # the examples warn of nothing
            exec(compile(block, "README.md", "exec"), namespace)
        printed.append(capsys.readouterr().out.strip())
    own_tracks, _, pipeline = printed
    assert f"prints `{own_tracks}`" in readme
    assert f"prints `{pipeline}`" in readme
    assert (in_tmp_path / "arm_labels.csv").read_text().startswith("track_id,label\n0,4\n")
