"""Control design: filter files, bending-filter search, templates and co-design.

The layer after :mod:`lvctl.signoff`: every design is scored against the sign-off's
requirements (:mod:`lvctl.signoff.requirements`).
"""

from lvctl._lazy import lazy_exports

_EXPORTS = {
    "FilterFile": "filter_file",
    "FilterSection": "filter_file",
    "ScheduleTargets": "filter_file",
    "read_filter": "filter_file",
    "write_filter": "filter_file",
    "FilterCoefficients": "filter_export",
    "SectionCoefficients": "filter_export",
    "filter_coefficients": "filter_export",
    "signoff_loops": "loop_export",
    "FilterDesign": "filter_search",
    "FilterParam": "filter_search",
    "FilterTemplate": "filter_search",
    "FrozenLoop": "filter_search",
    "low_pass_notch_template": "filter_search",
    "optimise_filter": "filter_search",
    "design_cases": "templates",
    "dispersed_plants": "templates",
    "design_loops": "templates",
    "design_bending_filter": "templates",
    "saturn_template": "templates",
    "allpass_template": "templates",
    "gain_template": "gain_template",
    "SignoffSearch": "search",
    "search_filter": "search",
    "CodesignSpace": "codesign_space",
    "CodesignResult": "codesign_space",
    "CodesignOptions": "options",
    "FilterDesignOptions": "options",
    "WindowSearchOptions": "options",
    "CodesignProblem": "codesign",
    "CodesignJob": "codesign_job",
    "CodesignDesign": "codesign_job",
    "codesign_vehicle": "codesign_job",
    "FilterJob": "filter_job",
    "FilterJobResult": "filter_job",
    "filter_design_vehicle": "filter_job",
    "codesign": "codesign",
}
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = list(_EXPORTS)
