"""A study file (YAML, given to snakemake with --configfile): checked here,
expanded into the runs, analyses and fssa groups the Snakefile builds.

Keys (anything else is an error):
  name             results go to results/NAME (default: the study file's stem)
  granflow         the granflow binary (default: granflow from PATH)
  dimension        2 or 3
  volume_fractions list of phi
  sizes            list of N (particles)
  seeds            list of system.seed values
  routes           list of md, aqs
  rates            md shear rates gammadot t0; the first is the one of the
                   avalanche statistics (fssa), all of them make the flow curves
  strain           total strain of the md runs (shear.strain)
  aqs_strain       total strain of the aqs runs (aqs.strain; default: strain)
  steady_strain    start of the steady state (output.steady_strain of the runs,
                   which fssa reads, and --from-strain of analyze; default 1.0)
  aqs_steady_strain  the same for the aqs runs (default: steady_strain)
  aqs_sizes        N of the aqs runs (default: sizes)
  threads          threads per job (default 1)
  set              {key: value} granflow --set keys for both routes
  md_set, aqs_set  {key: value} --set keys for one route only
  analyze_args     extra arguments of granflow analyze (list of strings)
  fssa_args        extra arguments of granflow fssa (list of strings)
"""
import numbers
import os
import shutil

REQUIRED = ("dimension", "volume_fractions", "sizes", "seeds", "routes", "strain")
OPTIONAL = ("name", "granflow", "rates", "aqs_strain", "steady_strain", "aqs_steady_strain", "aqs_sizes", "threads", "set", "md_set", "aqs_set", "analyze_args", "fssa_args")


class StudyError(Exception):
    pass


def _numbers(cfg, key, kind, positive=True):
    v = cfg[key]
    if not isinstance(v, list) or not v:
        raise StudyError(f"study key '{key}' must be a non-empty list, got {v!r}")
    for x in v:
        if isinstance(x, bool) or not isinstance(x, kind) or (positive and not x > 0):
            raise StudyError(f"study key '{key}': {x!r} is not a positive {kind.__name__ if kind is int else 'number'}")
    if len(set(v)) != len(v):
        raise StudyError(f"study key '{key}' repeats a value: {v}")
    return v


def _positive(cfg, key, v):
    if isinstance(v, bool) or not isinstance(v, numbers.Real) or not v > 0:
        raise StudyError(f"study key '{key}' must be a positive number, got {v!r}")
    return v


def _toml(v):
    """A YAML value as the TOML value granflow --set takes."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    raise StudyError(f"--set value {v!r} must be a number, boolean or string")


def _sets(cfg, key):
    v = cfg.get(key, {}) or {}
    if not isinstance(v, dict):
        raise StudyError(f"study key '{key}' must be a mapping of granflow config keys to values")
    return [f"{k}={_toml(x)}" for k, x in v.items()]


def _args(cfg, key):
    v = cfg.get(key, []) or []
    if not isinstance(v, list) or not all(isinstance(x, (str, int, float)) for x in v):
        raise StudyError(f"study key '{key}' must be a list of command-line arguments")
    return [str(x) for x in v]


def load(cfg, configfiles):
    unknown = sorted(set(cfg) - set(REQUIRED) - set(OPTIONAL))
    if unknown:
        raise StudyError(f"unknown study key(s) {', '.join(repr(k) for k in unknown)}; known keys: "
                         f"{', '.join(REQUIRED + OPTIONAL)}")
    missing = [k for k in REQUIRED if k not in cfg]
    if missing:
        raise StudyError(f"the study file lacks the key(s) {', '.join(missing)} (give it with --configfile)")
    s = {}
    s["dimension"] = cfg["dimension"]
    if s["dimension"] not in (2, 3):
        raise StudyError(f"study key 'dimension' must be 2 or 3, got {cfg['dimension']!r}")
    s["phis"] = _numbers(cfg, "volume_fractions", numbers.Real)
    s["sizes"] = _numbers(cfg, "sizes", int)
    s["aqs_sizes"] = _numbers(cfg, "aqs_sizes", int) if "aqs_sizes" in cfg else s["sizes"]
    s["seeds"] = _numbers(cfg, "seeds", int)
    routes = cfg["routes"]
    if not isinstance(routes, list) or not routes or not set(routes) <= {"md", "aqs"} or len(set(routes)) != len(routes):
        raise StudyError(f"study key 'routes' must be a list of md and/or aqs, got {routes!r}")
    s["routes"] = routes
    if "md" in routes:
        if "rates" not in cfg:
            raise StudyError("the md route needs the study key 'rates' (shear rates gammadot t0)")
        s["rates"] = _numbers(cfg, "rates", numbers.Real)
    else:
        s["rates"] = []
    s["strain"] = _positive(cfg, "strain", cfg["strain"])
    s["aqs_strain"] = _positive(cfg, "aqs_strain", cfg.get("aqs_strain", s["strain"]))
    s["steady_strain"] = cfg.get("steady_strain", 1.0)
    if isinstance(s["steady_strain"], bool) or not isinstance(s["steady_strain"], numbers.Real) \
            or s["steady_strain"] < 0:
        raise StudyError(f"study key 'steady_strain' must be a number >= 0, got {s['steady_strain']!r}")
    s["aqs_steady_strain"] = cfg.get("aqs_steady_strain", s["steady_strain"])
    if isinstance(s["aqs_steady_strain"], bool) or not isinstance(s["aqs_steady_strain"], numbers.Real) \
            or s["aqs_steady_strain"] < 0:
        raise StudyError(f"study key 'aqs_steady_strain' must be a number >= 0, got {s['aqs_steady_strain']!r}")
    steady = {"strain": "steady_strain", "aqs_strain": "aqs_steady_strain"}
    for key in ("strain", "aqs_strain"):
        if key == "strain" and "md" not in routes or key == "aqs_strain" and "aqs" not in routes:
            continue
        if not s[key] > s[steady[key]]:
            raise StudyError(f"study key '{key}' ({s[key]}) must exceed {steady[key]} ({s[steady[key]]}): "
                             "the runs would have no steady state")
    s["analyze_args"] = {route: ["--from-strain", repr(s[steady[total]])] + _args(cfg, "analyze_args")
                         for route, total in (("md", "strain"), ("aqs", "aqs_strain"))}
    s["fssa_args"] = _args(cfg, "fssa_args")  # fssa reads each run's output.steady_strain
    s["threads"] = cfg.get("threads", 1)
    if isinstance(s["threads"], bool) or not isinstance(s["threads"], int) or s["threads"] < 1:
        raise StudyError(f"study key 'threads' must be a positive integer, got {s['threads']!r}")
    s["set"] = {"md": _sets(cfg, "set") + _sets(cfg, "md_set"), "aqs": _sets(cfg, "set") + _sets(cfg, "aqs_set")}
    stem = os.path.splitext(os.path.basename(configfiles[-1]))[0] if configfiles else "study"
    s["name"] = str(cfg.get("name", stem))
    exe = str(cfg.get("granflow", "granflow"))
    found = shutil.which(exe)
    if not found:
        raise StudyError(f"granflow binary '{exe}' not found (put granflow on PATH or set the study key 'granflow')")
    s["granflow"] = os.path.abspath(found)
    return s


def runs(s):
    """{run name: {mode, phi, N, seed, rate, args}}; the run's files are runs/NAME.{h5,json}."""
    out = {}
    for phi in s["phis"]:
        for n in sorted(set(s["sizes"]) | (set(s["aqs_sizes"]) if "aqs" in s["routes"] else set())):
            for seed in s["seeds"]:
                base = [f"system.dimension={s['dimension']}", f"system.volume_fraction={phi!r}",
                        f"system.particles={n}", f"system.seed={seed}"]
                md_base = base + [f"output.steady_strain={s['steady_strain']!r}"]
                aqs_base = base + [f"output.steady_strain={s['aqs_steady_strain']!r}"]
                if "md" in s["routes"] and n in s["sizes"]:
                    for rate in s["rates"]:
                        name = f"md_phi{phi}_N{n}_rate{rate}_s{seed}"
                        out[name] = dict(mode="md", phi=phi, N=n, seed=seed, rate=rate,
                                         sets=md_base + [f"shear.strain={s['strain']!r}", f"shear.rate={rate!r}"]
                                         + s["set"]["md"])
                if "aqs" in s["routes"] and n in s["aqs_sizes"]:
                    name = f"aqs_phi{phi}_N{n}_s{seed}"
                    out[name] = dict(mode="aqs", phi=phi, N=n, seed=seed, rate=None,
                                     sets=aqs_base + [f"aqs.strain={s['aqs_strain']!r}"] + s["set"]["aqs"])
    return out


def analyses(s, all_runs):
    """{analysis name: [run names]}: the seeds of one (route, phi, N, rate) pooled."""
    out = {}
    for name, r in all_runs.items():
        key = f"{r['mode']}_phi{r['phi']}_N{r['N']}" + (f"_rate{r['rate']}" if r["mode"] == "md" else "")
        out.setdefault(key, []).append(name)
    return out


def fssa_groups(s, all_runs, all_analyses):
    """{phi label: (run names, analysis names)}: all sizes, seeds and routes at one phi; md at the first rate."""
    out = {}
    first_rate = s["rates"][0] if s["rates"] else None
    for phi in s["phis"]:
        sel = [n for n, r in all_runs.items() if r["phi"] == phi and (r["mode"] == "aqs" or r["rate"] == first_rate)]
        ana = [a for a, members in all_analyses.items() if set(members) <= set(sel)]
        out[f"phi{phi}"] = (sel, ana)
    return out
