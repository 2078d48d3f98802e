import csv
import io
import re
import time
from contextlib import redirect_stderr

import numpy as np
import pytest

import avglove.reproduce as reproduce_package
import avglove.reproduce.scheduler as scheduler
from avglove.cli import main
from avglove.progress import Progress
from avglove.reproduce import FIGURES, ORDER, SECTIONS
from avglove.reproduce import reproduce as run_reproduce
from avglove.reproduce.context import Context, Section, Settings
from avglove.thesis import thesis_values


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """The command line's ``reproduce --quick``, with the result the package's function returned to it."""
    out = tmp_path_factory.mktemp("reproduce")
    returned = []

    def keep(*args, **kwargs):
        returned.append(run_reproduce(*args, **kwargs))
        return returned[-1]

    first = scheduler.SECTIONS[0]

    def slowed(context):  # a stage that computes for a while without a word
        time.sleep(2.5)
        return first(context)

    slowed.__module__ = first.__module__
    log = _TimedLog()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(reproduce_package, "reproduce", keep)
        patch.setattr(scheduler, "SECTIONS", (slowed, *scheduler.SECTIONS[1:]))
        patch.setattr(Progress, "HEARTBEAT_S", HEARTBEAT_S)
        with redirect_stderr(log):
            assert main(["reproduce", "--quick", "--out", str(out)]) == 0
    PROGRESS[:] = log.lines
    return out, returned[0]


@pytest.fixture(scope="module")
def one_after_the_other(tmp_path_factory):
    """``reproduce --quick --processes 1``: every section in this process, one after the other."""
    out = tmp_path_factory.mktemp("sequential")
    return out, reproduce_package.reproduce(out, quick=True, processes=1)


PROGRESS: list[tuple[float, str]] = []
"""What the fixture's run wrote to standard error: (time, line)."""


HEARTBEAT_S = 0.5
"""The heartbeat of the fixture's run (the default, 8 s, scaled down so that a short run shows it)."""


class _TimedLog(io.StringIO):
    """Standard error that keeps when each line came."""

    def __init__(self) -> None:
        super().__init__()
        self.lines: list[tuple[float, str]] = []

    def write(self, text: str) -> int:
        self.lines += [(time.monotonic(), line) for line in text.splitlines() if line]
        return super().write(text)


def test_the_run_writes_a_line_at_least_every_heartbeat(quick_run):
    """``reproduce 2>err | cat``: a line per stage and, within one (a slowed stage here, five heartbeats long),
    lines that say it is still working. What is asserted is what is written, not how fast (a loaded machine
    delays a line; timings belong in benchmarks)."""
    assert quick_run and PROGRESS
    lines = PROGRESS
    assert len(lines) > 2 * len(reproduce_package.SECTIONS), lines[:5]
    assert any("computing" in text and "(still working)" in text for _, text in lines[:8]), lines[:8]
    assert Progress.HEARTBEAT_S + 0.5 <= 10.0  # the default: a line at least every 10 s


@pytest.fixture(scope="module")
def quick(quick_run):
    return quick_run[0]


def test_every_figure_and_its_data_exist(quick):
    for name in FIGURES:
        png = quick / "figures" / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        assert (quick / "data" / f"{name}.csv").stat().st_size > 0, name


def test_comparison_has_every_table_objective(quick):
    with open(quick / "comparison.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == [
        "section",
        "quantity",
        "source",
        "reference",
        "avglove",
        "rel_diff",
        "tolerance",
        "model_tolerance",
        "status",
        "note",
    ]
    quantities = {r["quantity"]: r for r in rows}
    tables = thesis_values()["tables_5_1_to_5_3"]
    for number, name in (("5.1", "low"), ("5.2", "medium"), ("5.3", "high")):
        for set_name in ("set1", "set2", "set3"):
            for j, objective in ((9, "T_pw"), (10, "T_fw")):
                row = quantities[f"Table {number} {set_name} {objective} (avglove at tabulated parameters)"]
                assert float(row["reference"]) == tables[name][set_name][j] and row["source"] == "thesis"
                assert abs(float(row["rel_diff"])) < 5e-3
                assert f"Table {number} {set_name} {objective} (avglove front, its {set_name})" in quantities
    assert abs(float(quantities["zone boundary finger (Hz)"]["rel_diff"])) < 1e-3
    assert quantities["zone boundary finger (Hz)"]["status"] == "agrees"
    assert sum(r["source"] == "ISO 5349-1" for r in rows) == 24
    assert {r["source"] for r in rows} == {"thesis", "ISO 5349-1"}


def test_comparison_statuses_are_honest(quick):
    """Every row's status follows the rule: within the printed precision plus the model tolerance agrees; else
    insensitive where the objectives do not care, a documented choice where another convention's number (in the
    note) is within it, disagrees otherwise."""
    from avglove.reproduce.comparison import STATUSES, printed_precision

    with open(quick / "comparison.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert {r["status"] for r in rows} <= set(STATUSES) and "agrees" in {r["status"] for r in rows}
    for r in rows:
        ref, ours, model = float(r["reference"]), float(r["avglove"]), float(r["model_tolerance"])
        precision = float(r["tolerance"]) * abs(ref) if ref else printed_precision(ref)
        printed = printed_precision(ref, 4 if r["quantity"].split()[3] in ("T_pw", "T_fw") else None)
        assert precision == pytest.approx(printed, rel=1e-9) or (
            precision == 0 and "read as exact" in r["note"]
        ), r

        def within(x, precision=precision, ref=ref, model=model):
            return abs(x - ref) <= precision + model * abs(x) + 1e-15

        assert (r["status"] == "agrees") == within(ours), r
        if r["status"] == "insensitive":
            assert float(r["note"].split("change by ")[1].split("%")[0]) < 0.1, r
        if r["status"] == "documented choice":
            alternative = float(re.findall(r"reproduced by [^:]+: ([-\d.e+]+)$", r["note"])[0])
            assert within(alternative), r
    palm = next(r for r in rows if r["quantity"] == "zone boundary palm (Hz)")
    assert palm["status"] == "documented choice" and "sqrt(k_3 / m_p)" in palm["note"]
    assert "reproduced by sqrt(2) x the relative-T peak: 43.1" in palm["note"]
    c5 = [r for r in rows if " c_5 (avglove front" in r["quantity"] and float(r["reference"]) == 0]
    assert c5 and all(r["status"] != "disagrees" for r in c5 if float(r["avglove"]) < 0.5)


def test_the_report_has_contents_linking_every_section_and_no_markup_shows(quick):
    import html as html_module

    page = (quick / "report.html").read_text()
    anchors = re.findall(r"<h2 id='([^']+)'>", page)
    toc = re.search(r"<nav class='toc'>(.*?)</nav>", page, re.S)
    assert "<h2" not in toc.group(1)  # the contents are not a section
    assert toc and len(anchors) >= len(ORDER), len(anchors)
    assert re.findall(r"href='#([^']+)'", toc.group(1)) == anchors
    assert len(set(anchors)) == len(anchors)
    body = re.sub(r"<nav class='toc'>.*?</nav>", " ", page, flags=re.S)
    body = re.sub(r"<(code|style)[^>]*>.*?</\1>", " ", body, flags=re.S)  # code spans show as written
    text = html_module.unescape(re.sub(r"<[^>]+>", " ", body))
    markup = r"(?<![\w*^])\*{1,2}[A-Za-z][^*]*[A-Za-z.]\*{1,2}(?![\w*])"  # *a title*, **bold** (not c_7^*)
    assert not re.search(markup, text), re.findall(r".{20}" + markup + r".{20}", text)[:3]
    assert not re.search(r"(?<!\w)_[A-Za-z][^_]*_(?!\w)", text), re.findall(
        r".{30}(?<!\w)_[A-Za-z].{30}", text
    )[:3]
    markdown = (quick / "report.md").read_text()
    assert "Contents:" in markdown.split("##", 1)[0]


def test_report_is_self_contained_and_shows_every_row(quick):
    html = (quick / "report.html").read_text()
    sources = re.findall(r"src='([^']*)'", html)
    assert len(sources) == len(FIGURES) and all(s.startswith("data:image/png;base64,") for s in sources)
    assert "http://" not in html and "https://" not in html
    markdown = (quick / "report.md").read_text()
    for name in FIGURES:
        assert f"figures/{name}.png" in markdown
    with open(quick / "comparison.csv", newline="") as handle:
        for row in csv.DictReader(handle):
            assert row["quantity"] in markdown
    gains = markdown[markdown.index("| range | T_pw: beyond the optimized glove |") :].split("\n\n")[0]
    rows = [line for line in gains.splitlines()[2:] if line.startswith("| ")]  # apart from the objective rows
    assert [r.split(" | ")[0] for r in rows] == ["| low", "| medium", "| high"], gains
    assert all(
        re.fullmatch(r"-?\d+\.\d\d%", cell.strip(" |")) for r in rows for cell in r.split(" | ")[1:]
    ), rows
    for number in (
        "3.2",
        "4.1",
        "4.2",
        "4.3",
        "4.4",
        "4.5",
        "4.6",
        "4.7",
        "5.2",
        "5.3",
        "5.4",
        "5.5",
        "5.6",
        "5.7",
        "5.8",
    ):
        assert f"Fig. {number}" in markdown, number


def test_reproduce_rejects_an_unwritable_folder(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["reproduce", "--quick", "--out", str(blocker / "out")]) == 2
    err = capsys.readouterr().err
    assert "is not a folder" in err and err.count("\n") == 1


def _claims(quick):
    with open(quick / "claims.csv", newline="") as handle:
        return list(csv.DictReader(handle))


def test_claims_cover_every_figure_of_chapters_4_and_5(quick):
    from avglove.reproduce.claims import COLUMNS

    rows = _claims(quick)
    assert (
        list(rows[0])
        == list(COLUMNS)
        == ["figure", "claim", "holds", "evidence", "section", "thesis_text", "holds_under"]
    )
    assert len(rows) >= 68 and {r["holds"] for r in rows} == {"true", "false"}
    figures = " ".join(r["figure"] for r in rows)
    for number in ("4.1", "4.2", "4.3", "4.4", "4.5", "4.6", "4.7", "5.2", "5.3", "5.4", "5.5", "5.6", "5.7"):
        assert f"Fig. {number}" in figures, number


def test_every_claim_quotes_the_thesis_at_the_strength_of_its_words(quick):
    """The quotation is the thesis's, in at most about 30 words; 'every frequency' only where the thesis says it."""
    from pathlib import Path

    seed = sorted((Path(__file__).parents[2] / "shared" / "seed").glob("*.txt"))
    if not seed:
        pytest.skip("the thesis's text (../shared/seed) is not beside this checkout")

    def plain(text):
        return re.sub(r"\s+([,.;:)])", r"\1", " ".join(text.split()))

    thesis = plain(seed[0].read_text())
    for r in _claims(quick):
        quote = r["thesis_text"]
        assert quote and r["section"].startswith("Sec. "), r
        assert len(quote.split()) <= 32, r["thesis_text"]
        for part in quote.split(" ... "):
            words = plain(part.replace("[m_g1, a misprint] ", ""))
            assert words.strip(" .") in thesis, (r["claim"], part)
        if "every frequency" in r["claim"]:
            assert "every frequency" in quote, r


def test_the_shipped_quotations_are_the_thesiss_and_each_is_used():
    """data/thesis_quotes.json: every quotation is found in the thesis's text, every key is quoted by a
    section, and every trend interval names one of them."""
    import ast
    import json
    from importlib import resources
    from pathlib import Path

    seed = sorted((Path(__file__).parents[2] / "shared" / "seed").glob("*.txt"))
    if not seed:
        pytest.skip("the thesis's text (../shared/seed) is not beside this checkout")

    def plain(text):
        return re.sub(r"\s+([,.;:)])", r"\1", " ".join(text.split()))

    thesis = plain(seed[0].read_text())
    data = json.loads(resources.files("avglove").joinpath("data/thesis_quotes.json").read_text("utf-8"))
    for key, text in data["quotes"].items():
        for part in text.split(" ... "):
            assert plain(part.replace("[m_g1, a misprint] ", "")).strip(" .") in thesis, (key, part)
    folder = Path(reproduce_package.__file__).parent / "sections"
    used = {
        node.args[0].value
        for path in folder.glob("*.py")
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.Call)
        and getattr(node.func, "id", "") == "quote"
        and node.args
        and isinstance(node.args[0], ast.Constant)
    }
    used |= {i["quote"] for t in data["trends"] for i in t["intervals"]}
    assert used == set(data["quotes"]), used ^ set(data["quotes"])
    assert len(set(data["quotes"].values())) == len(data["quotes"]), "a quotation stands twice"


def _numbers(text):
    return [float(x) for x in re.findall(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?", text)]


def test_the_m_g1_and_c_4_claims_fail_with_their_numbers(quick):
    rows = {(r["figure"], r["claim"]): r for r in _claims(quick)}
    peak = rows["Fig. 4.5c", "increasing m_g1 moves the dominant resonance peak to a higher frequency"]
    low, high = (
        float(x)
        for x in re.findall(r"at ([\d.]+) Hz for 0.25x m_g1, ([\d.]+) Hz for 4x", peak["evidence"])[0]
    )
    assert peak["holds"] == "false" and 150 < low < 170 and 90 < high < 105, peak["evidence"]
    c4 = rows["Fig. 4.7a", "only low c_4 gives better palm isolation at f_A"]
    start, end = (float(x) for x in re.findall(r"\(([\d.]+) to ([\d.]+) from", c4["evidence"])[0])
    assert (
        c4["holds"] == "false" and "at 31.8 Hz" in c4["evidence"] and start == pytest.approx(1.01, abs=0.01)
    )
    assert end < start, c4["evidence"]
    swapped = rows["Fig. 4.7a", "at f_I, low c_4 is not what gives better palm isolation"]
    assert swapped["holds"] == "false" and "least at c_4 = 0.01 N s/m" in swapped["evidence"]


READING_DEPENDENT = (
    "no specific trend of T_p with m_g4 between 234-337 Hz",
    "increasing c_7 decreases T_p between 1-500 Hz",
    "increasing k_7 decreases T_p between 5-40 Hz",
    "increasing k_7 increases T_p between 40-135 Hz",
    "no specific trend of T_p with k_7 between 267-462 Hz",
    "no specific trend of T_f with m_g3 between 221-345 Hz",
    "no specific trend of T_f with c_6 between 235-482 Hz",
    "no specific trend of T_f with k_6 between 164-500 Hz",
)
"""The review's rows 14, 17, 19, 21, 23, 27, 34 and 36: their verdicts change with the spread or the pairing."""


def test_verdicts_under_every_reading(quick_run):
    """Rows whose verdict a reading changes say so in holds_under and in the report's 'depends' table."""
    from avglove.reproduce.claims import depends_on_reading

    out, result = quick_run
    claims = {c.claim: c for c in result.claims}
    for claim in READING_DEPENDENT:
        assert depends_on_reading(claims[claim]), (claim, claims[claim].holds_under)
    assert "0.5-2x, one at a time" in claims["increasing k_7 decreases T_p between 5-40 Hz"].holds_under
    assert claims["increasing k_7 decreases T_p between 5-40 Hz"].holds is False
    assert (
        "0.25-4x, pairs proportional"
        in claims["no specific trend of T_f with k_6 between 164-500 Hz"].holds_under
    )
    crossings = claims["with rising c_4, T_f(f_A) drops below T_f(f_I) at c_4*, then rises above it again"]
    assert (
        "damping to 1e5 N s/m" in crossings.holds_under
        and "damping to 1000 N s/m" not in crossings.holds_under
    )
    # Fig. 4.7c: a minimum, then a constant: it settles within a decade more of damping (issue 43)
    settles = claims["T_p first falls with c_7 to a minimum c_7*, then rises to a constant"]
    assert settles.holds is False and settles.holds_under == ("damping to 1e6 N s/m",), settles.holds_under
    markdown = (out / "report.md").read_text()
    section = markdown.split("## Where the model and the thesis's text disagree")[1].split("\n## ")[0]
    depends = section.split("*Depends on the reading")[1]
    for claim in READING_DEPENDENT:
        assert claims[claim].evidence.replace("|", "\\|") in depends, claim


def test_verdicts_do_not_depend_on_the_grid(one_after_the_other):
    """Every claim decided again on grids twice as fine gives the same verdict (in the run that computed
    the sections in this process, where their claims keep what rechecks them)."""
    _, result = one_after_the_other
    rechecked = [c for c in result.claims if c.recheck is not None]
    assert len(rechecked) >= 55
    changed = [c.claim for c in rechecked if c.recheck() != c.holds]
    assert not changed, changed


def test_a_share_converges_on_its_grid():
    from avglove.reproduce.claims import GRID_TOL, converged, midpoints

    value, n = converged(lambda n: float(np.mean(midpoints(5.0, 40.0, n, "linear") < 12.5)))
    assert value == pytest.approx(7.5 / 35, rel=GRID_TOL) and n > 64


def test_section_4_2_trend_boundaries_within_2_percent(quick):
    with open(quick / "comparison.csv", newline="") as handle:
        rows = [r for r in csv.DictReader(handle) if "trend boundary" in r["quantity"]]
    assert len(rows) == 3
    for row in rows:
        assert abs(float(row["rel_diff"])) < 0.02, row


def test_the_report_opens_with_the_summary_and_the_disagreements(quick):
    markdown = (quick / "report.md").read_text()
    assert (
        markdown.index("## Summary")
        < markdown.index("## Where the model and the thesis's text disagree")
        < markdown.index("## Parameters (Table 4.1)")
    )
    section = markdown.split("## Where the model and the thesis's text disagree")[1].split("\n## ")[0]
    false = [r for r in _claims(quick) if r["holds"] == "false"]
    assert false and all(r["evidence"].replace("|", "\\|") in section for r in false)
    assert f"**{len(false)} do not**" in markdown and "**What reproduces.**" in markdown


def test_report_renders_offline_in_a_real_browser(quick, tmp_path, chromium):
    sync_playwright, executable = chromium
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=executable, args=["--headless", "--no-sandbox", "--disable-gpu"]
        )
        context = browser.new_context(offline=True)
        page = context.new_page()
        requested = []
        page.on(
            "request", lambda r: requested.append(r.url) if not r.url.startswith(("file:", "data:")) else None
        )
        page.goto((quick / "report.html").as_uri())
        headings = page.eval_on_selector_all("h2", "els => els.map(e => e.textContent)")
        assert headings[:2] == ["Summary", "Where the model and the thesis's text disagree"]
        loaded = page.eval_on_selector_all("img", "els => els.map(e => e.complete && e.naturalWidth > 0)")
        assert len(loaded) == len(FIGURES) and all(loaded)
        page.screenshot(path=str(tmp_path / "report.png"))
        browser.close()
    assert requested == []


def test_optimized_gloves_shown_over_1_1250_hz_with_their_trade_offs(quick):
    for name in ("fig_5_5_optimized_low", "fig_5_6_optimized_medium", "fig_5_7_optimized_high"):
        with open(quick / "data" / f"{name}.csv", newline="") as handle:
            f = [float(r["frequency_hz"]) for r in csv.DictReader(handle)]
        assert f[0] == pytest.approx(1.0) and f[-1] == pytest.approx(1250.0), name
    with open(quick / "tradeoffs.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 13 and sum(r["optimized_for"] != "" for r in rows) == 12
    gel = next(r for r in rows if r["optimized_for"] == "")  # optimized for no band: nothing outside one
    assert gel["max_T_p_outside"] == gel["max_T_f_outside_at_hz"] == "" and "nan" not in ",".join(
        gel.values()
    )
    high2 = next(r for r in rows if r["glove"].startswith("high set2"))
    # the high-range Set 2 buys its high-range T_fw with a finger resonance below the band (Sec. 5.2 does not say)
    assert float(high2["max_T_f"]) > 2 and 80 < float(high2["max_T_f_at_hz"]) < 95
    markdown = (quick / "report.md").read_text()
    assert "What the optimized gloves cost outside their band" in markdown
    ours = next(r for r in rows if r["glove"] == "avglove high Set 2")
    value, at = float(ours["max_T_f_outside"]), float(ours["max_T_f_outside_at_hz"])
    assert value > 2 and at < 200, ours
    summary = markdown.split("## Summary")[1].split("\n## ")[0]
    assert f"avglove's Set 2 reaches T_f = {value:.3g} at {at:.4g} Hz" in summary.split("high range")[1]


def test_reproduce_is_a_short_loop_over_one_module_per_section():
    import ast
    import inspect
    from pathlib import Path

    source = inspect.getsource(run_reproduce)
    node = ast.parse(source).body[0]
    assert node.end_lineno - node.lineno + 1 < 60
    folder = Path(reproduce_package.__file__).parent / "sections"
    modules = {f.__module__.rsplit(".", 1)[1] for f in SECTIONS}
    assert modules == set(ORDER) and len(ORDER) == len(SECTIONS) == len(modules)
    assert {p.stem for p in folder.glob("*.py")} == modules | {"__init__"}


def test_every_figure_comes_from_a_section(quick_run):
    out, result = quick_run
    assert [s.name for s in result.sections] == list(ORDER)
    assert sorted(result.figures) == sorted(FIGURES)
    assert sum(len(s.comparison.rows) for s in result.sections) == len(result.comparison)


def test_every_number_in_the_prose_comes_from_its_sections_data(quick_run):
    """A number a section's text prints must be one its section recorded (its facts, its tables)."""
    from prose_numbers import unexplained, values

    _, result = quick_run
    missing = []
    for section in result.sections:
        recorded = [*values(section.facts), *values(list(section.cells()))]
        missing += [f"{section.name}: {m}" for m in unexplained(section.prose(), recorded)]
    assert not missing, "numbers typed into the prose: " + "; ".join(missing)


@pytest.mark.parametrize(
    ("text", "facts", "found"),
    [
        ("over bands 14-23 (25-200 Hz)", {}, ["'14'", "'23'", "'25'", "'200'"]),
        ("over bands 14-23 (25-200 Hz)", {"bands": (14, 23), "hz": (25.0, 200.0)}, []),
        ("the preset; 0-500 Hz", {"spread": (0.25, 4.0), "f": (1.0, 500.0)}, ["'0'"]),
        (
            "within 0.154% and 80% of 4,000 points, 1e-10",
            {"a": 0.0015432, "b": 0.8, "c": 4000, "d": 1e-10},
            [],
        ),
        ("within 0.16%", {"a": 0.0015432}, ["'0.16%'"]),
        ("Fig. 4.4e, Tables 5.1-5.3, Set 2, ISO 10819:2013, k_7, S1, m/s^2", {}, []),
    ],
)
def test_the_prose_check_finds_typed_numbers(tmp_path, text, facts, found):
    from prose_numbers import unexplained, values

    section = Context(out=tmp_path, settings=Settings.quick_run()).section("demo")
    section.text(text)
    section.record(facts)
    missing = unexplained(section.prose(), list(values(section.facts)))
    assert [m.split(" in ")[0] for m in missing] == found


def test_a_section_reads_only_what_ran_before(tmp_path):
    context = Context(out=tmp_path, settings=Settings.quick_run())
    with pytest.raises(KeyError, match="has not run yet"):
        context.results_of("optimization")
    context.sections["demo"] = Section(name="demo", title="", out=tmp_path, results={"x": 1})
    assert context.results_of("demo") == {"x": 1}


def test_the_comparison_as_the_guide_embeds_it_is_the_csv_for_a_reader(quick, tmp_path):
    """The docs embed comparison_shown.csv: the same rows, numbers to CELL_DIGITS, differences in percent."""
    from avglove.report import CELL_DIGITS
    from avglove.reproduce.comparison import SHOWN_COLUMNS, write_shown_csv

    shown = write_shown_csv(quick / "comparison.csv", tmp_path / "shown.csv")
    with open(quick / "comparison.csv", newline="") as a, open(shown, newline="") as b:
        full, readable = list(csv.DictReader(a)), list(csv.DictReader(b))
    assert list(readable[0]) == list(SHOWN_COLUMNS) and len(readable) == len(full)
    for row, seen in zip(full, readable):
        assert seen["quantity"] == row["quantity"] and seen["status"] == row["status"]
        assert seen["avglove"] == f"{float(row['avglove']):.{CELL_DIGITS}g}"
        assert seen["rel. diff"].endswith("%") or seen["rel. diff"].startswith("-")


def test_the_report_is_the_same_byte_for_byte_one_section_after_the_other(quick_run, one_after_the_other):
    """The fixture's run computed the sections that do not read each other at once, on the cores; one
    after the other, in the thesis's order, every file comes out the same."""
    out, _ = quick_run
    tmp_path, _ = one_after_the_other
    ours = {p.relative_to(out): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}
    sequential = {p.relative_to(tmp_path): p.read_bytes() for p in sorted(tmp_path.rglob("*")) if p.is_file()}
    assert sorted(ours) == sorted(sequential)
    differ = [str(name) for name in ours if ours[name] != sequential[name]]
    assert not differ, f"{len(differ)} of {len(ours)} files differ: {differ[:5]}"
    assert len(ours) > 50


def test_every_section_declares_the_sections_it_reads():
    """What reproduce's scheduling relies on: a section reading another's results names it in NEEDS, and one
    reading every section's rows or claims says NEEDS = "all"."""
    import ast
    import inspect
    import sys

    for build in SECTIONS:
        module = sys.modules[build.__module__]
        tree = ast.parse(inspect.getsource(module))
        read, everything = set(), False
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
                if node.func.attr == "results_of" and node.args and isinstance(node.args[0], ast.Constant):
                    read.add(node.args[0].value)
                everything |= (
                    node.func.attr in ("comparison", "claims")
                    and getattr(node.func.value, "id", "") == "context"
                )
            if isinstance(node, ast.Compare) and isinstance(node.left, ast.Constant):
                if any(getattr(c, "attr", "") == "sections" for c in node.comparators):
                    read.add(node.left.value)  # "optimization" in context.sections
        declared = getattr(module, "NEEDS", ())
        name = build.__module__
        if everything:
            assert declared == "all", name
        else:
            assert read <= set(declared) and declared != "all", (name, read, declared)
    here = [build.__module__.rsplit(".", 1)[1] for build in SECTIONS if scheduler._runs_here(build)]
    assert here == ["optimization", "claims", "comparison", "summary"], here


def test_ctrl_c_at_the_terminal_stops_reproduce_and_its_workers_in_one_line(tmp_path):
    """SIGINT to the whole process group (as a terminal sends it) while sections run in worker processes:
    one line, exit 130, no worker's traceback, and nothing more is written once the command has ended."""
    import os
    import signal
    import subprocess
    import sys

    out = tmp_path / "report"
    with subprocess.Popen(
        [sys.executable, "-m", "avglove", "reproduce", "--quick", "--out", str(out), "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    ) as process:
        deadline = time.monotonic() + 60
        while not (out / "figures").exists() and time.monotonic() < deadline:  # the workers are writing
            time.sleep(0.2)
        os.killpg(process.pid, signal.SIGINT)
        _, err = process.communicate(timeout=60)
    assert process.returncode in (130, -signal.SIGINT), (process.returncode, err)
    assert "Traceback" not in err and err.strip().endswith("interrupted"), err
    written = sorted(p.name for p in out.rglob("*"))
    time.sleep(3)
    assert sorted(p.name for p in out.rglob("*")) == written, "a worker went on writing"
