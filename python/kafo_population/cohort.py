"""The cohort model: how virtual patient `index` of cohort `seed` is sampled.

Everything a patient is made of is a pure function of (seed, index): the generator is
``random.Random(f"kafo-cohort-v2:{seed}:{index}")`` (Python's string seeding hashes with
SHA-512, and ``random()`` is guaranteed to give the same sequence for the same seed across
Python versions), normal deviates come from ``statistics.NormalDist().inv_cdf`` of its
uniforms, and the draws are taken in a fixed order. So a patient does not depend on the
cohort size, on which worker runs it, or on the order of completion.

The model (docs/population.md explains the choices):

* Indices 0, 1, 2 are the paper's three patients (Table 1: low, fair, high disability;
  AIS C weakness, 57.75 kg, β 0.1 / 0.5 / 0.9, T*_o = 100 N·m at every joint).
* Index ≥ 3: AIS grade B, C or D with probabilities 0.2, 0.5, 0.3.
* Weakness factors p_j (SPEC §5: the fraction of muscle group j's maximal isometric force
  the patient can still activate; 1 innervated, 0 fully denervated), lognormal about the
  grade's median vector with a shared severity and a per-muscle spread::

      p_j = min(1, m_{g,j} · exp(0.25·s + 0.35·z_j)),   s, z_j ~ N(0, 1)

  Medians m_g: the hip muscles above a lumbar lesion (iliopsoas, glutei) 0.8 / 1.0 / 1.0 for
  B / C / D, the six others 0.05 / 0.2 / 0.6. The grade-C median is the paper's AIS C
  vector [1, 0.2, 1, 0.2, 0.2, 0.2, 0.2, 0.2].
* Body height and mass, drawn together through the body-mass index: height
  h ~ N(1.70 m, 0.09 m) clipped to [1.45, 2.05] m, BMI ~ N(24, 3.5) kg/m² clipped to
  [17, 35], mass = BMI·h² (rounded to 0.1 kg; 35.7–147.1 kg by construction). Adult mixed-sex
  stature (≈ 1.63 m women, 1.76 m men, SD ≈ 0.07 each: pooled SD ≈ 0.09) and a BMI spread
  typical of adult surveys; the BMI is drawn independently of the height because the BMI
  is, by design, nearly uncorrelated with stature. The height goes to kafo as
  ``--height``: the segment lengths scale with it (docs/model.md, "Patient body").
* β from the weakness: the disability index D = 1 − Σ F_max,j p_j / Σ F_max,j (the share of
  the healthy maximal force that is lost, SPEC §5 table), and
  β = clip(0.5 + 1.2·(D − D_C) + 0.05·z_β, 0.05, 0.95), D_C = 0.657 the AIS C patient's, so
  the paper's "fair" patient gets β = 0.5 and weaker patients lean on the orthosis more.
* Orthosis limits T*_o: hip and ankle 100 N·m; knee 60, 80 or 100 N·m with equal
  probability (three device sizes).
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass, field
from statistics import NormalDist
from typing import Optional

MODEL_VERSION = "kafo-cohort-v2"

# Per muscle, in the SPEC §2 order (model/src/muscle/params.rs MUSCLE_NAMES: iliopsoas,
# rectus femoris, glutei, hamstrings, vasti, gastrocnemius, tibialis anterior, soleus).
# F_max of SPEC §5 [N], the weights of the disability index.
F_MAX = (1500.0, 1200.0, 3000.0, 3000.0, 7000.0, 3000.0, 2500.0, 4000.0)
AIS_C_WEAKNESS = (1.0, 0.2, 1.0, 0.2, 0.2, 0.2, 0.2, 0.2)
PROXIMAL = (0, 2)  # iliopsoas, glutei

GRADE_PROBABILITIES = (("B", 0.2), ("C", 0.5), ("D", 0.3))
# (hip muscles, the other six) medians per grade.
GRADE_MEDIANS = {"B": (0.8, 0.05), "C": (1.0, 0.2), "D": (1.0, 0.6)}
SEVERITY_SD = 0.25
MUSCLE_SD = 0.35
HEIGHT_MEAN, HEIGHT_SD, HEIGHT_RANGE = 1.70, 0.09, (1.45, 2.05)
BMI_MEAN, BMI_SD, BMI_RANGE = 24.0, 3.5, (17.0, 35.0)
BETA_SLOPE, BETA_SD, BETA_RANGE = 1.2, 0.05, (0.05, 0.95)
KNEE_LIMITS = (60.0, 80.0, 100.0)
HIP_ANKLE_LIMIT = 100.0

# The paper's patients (cli/src/study, src/model/patient.rs PRESETS).
PRESETS = (("low", 0.1), ("fair", 0.5), ("high", 0.9))
PRESET_BODY_MASS = 57.75

_NORMAL = NormalDist()


def disability_index(weakness) -> float:
    """D = 1 − Σ F_max,j p_j / Σ F_max,j: the share of the healthy maximal force lost."""
    return 1.0 - sum(f * p for f, p in zip(F_MAX, weakness)) / sum(F_MAX)


D_AIS_C = disability_index(AIS_C_WEAKNESS)


@dataclass(frozen=True)
class VirtualPatient:
    seed: int
    index: int
    ais_grade: str
    weakness: tuple
    body_mass: float
    beta: float
    orthosis_max_torque: tuple
    preset: Optional[str] = None
    # Body height [m]; None: Winter's subject, the model's default (the paper's patients).
    height: Optional[float] = None
    name: str = field(default="")

    @property
    def mean_weakness(self) -> float:
        """Unweighted mean of the eight p_j (1 = no weakness)."""
        return sum(self.weakness) / len(self.weakness)

    @property
    def disability_index(self) -> float:
        return disability_index(self.weakness)

    @property
    def bmi(self) -> Optional[float]:
        return None if self.height is None else self.body_mass / self.height**2

    def body_args(self) -> list:
        """The kafo options of this body: ``--height M --body-mass KG`` (none for the
        paper's patients, which are Winter's subject at their JSON body mass)."""
        if self.height is None:
            return []
        return ["--height", repr(self.height), "--body-mass", repr(self.body_mass)]

    def patient_json(self) -> dict:
        """The kafo patient file (cli/src/study/patient_file.rs)."""
        return {
            "name": self.name,
            "weakness": list(self.weakness),
            "body_mass": self.body_mass,
            "beta": self.beta,
            "orthosis_max_torque": list(self.orthosis_max_torque),
        }

    def inputs(self) -> dict:
        """The sampled inputs as row columns."""
        row = {
            "index": self.index,
            "seed": self.seed,
            "name": self.name,
            "preset": self.preset,
            "ais_grade": self.ais_grade,
        }
        for j, p in enumerate(self.weakness, start=1):
            row[f"weakness_{j}"] = p
        row["mean_weakness"] = self.mean_weakness
        row["disability_index"] = self.disability_index
        row["body_mass"] = self.body_mass
        row["height"] = self.height
        row["beta"] = self.beta
        for joint, t in zip(("hip", "knee", "ankle"), self.orthosis_max_torque):
            row[f"orthosis_max_torque_{joint}"] = t
        return row


def _normal(rng: random.Random) -> float:
    # inv_cdf needs 0 < u < 1; random() can return exactly 0.
    u = rng.random()
    while u <= 0.0:
        u = rng.random()
    return _NORMAL.inv_cdf(u)


def _clip(x: float, lo_hi) -> float:
    return min(max(x, lo_hi[0]), lo_hi[1])


def sample_body(rng: random.Random):
    """(height [m] rounded to 1 mm, BMI [kg/m²]): two normal draws, in this order."""
    height = round(_clip(HEIGHT_MEAN + HEIGHT_SD * _normal(rng), HEIGHT_RANGE), 3)
    bmi = _clip(BMI_MEAN + BMI_SD * _normal(rng), BMI_RANGE)
    return height, bmi


def sample_patient(seed: int, index: int) -> VirtualPatient:
    """Patient `index` of cohort `seed` (see the module documentation)."""
    if index < 0:
        raise ValueError(f"patient index must be ≥ 0, got {index}")
    name = f"s{seed}-p{index}"
    if index < len(PRESETS):
        preset, beta = PRESETS[index]
        return VirtualPatient(
            seed=seed,
            index=index,
            ais_grade="C",
            weakness=AIS_C_WEAKNESS,
            body_mass=PRESET_BODY_MASS,
            beta=beta,
            orthosis_max_torque=(100.0, 100.0, 100.0),
            preset=preset,
            name=f"{name} ({preset})",
        )
    rng = random.Random(f"{MODEL_VERSION}:{seed}:{index}")
    # Fixed draw order: grade, severity, 8 muscles, height, BMI, β noise, knee limit.
    u = rng.random()
    grade = GRADE_PROBABILITIES[-1][0]
    acc = 0.0
    for g, p in GRADE_PROBABILITIES:
        acc += p
        if u < acc:
            grade = g
            break
    severity = _normal(rng)
    hip, other = GRADE_MEDIANS[grade]
    weakness = []
    for j in range(len(F_MAX)):
        median = hip if j in PROXIMAL else other
        p = median * math.exp(SEVERITY_SD * severity + MUSCLE_SD * _normal(rng))
        weakness.append(min(1.0, round(p, 4)))
    height, bmi = sample_body(rng)
    mass = round(bmi * height * height, 1)
    d = disability_index(weakness)
    beta = 0.5 + BETA_SLOPE * (d - D_AIS_C) + BETA_SD * _normal(rng)
    beta = round(min(max(beta, BETA_RANGE[0]), BETA_RANGE[1]), 3)
    knee = KNEE_LIMITS[min(int(rng.random() * len(KNEE_LIMITS)), len(KNEE_LIMITS) - 1)]
    return VirtualPatient(
        seed=seed,
        index=index,
        ais_grade=grade,
        weakness=tuple(weakness),
        body_mass=mass,
        beta=beta,
        orthosis_max_torque=(HIP_ANKLE_LIMIT, knee, HIP_ANKLE_LIMIT),
        name=name,
        height=height,
    )
