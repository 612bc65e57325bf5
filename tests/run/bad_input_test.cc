#include "run_helpers.h"

namespace sphfem::testing
{
namespace
{
const std::string valid_method = "subsection Method fem-p1\n"
                                 "  set Kind = fem\n"
                                 "  set Number of elements = 10\n"
                                 "end\n";
const std::string valid_header = "set Output directory = results\n"
                                 "set Methods = fem-p1\n";
/// An elastic square on rollers, with valid_method.
const std::string elastic_header = "set Dimension = 2\nset Equation = elasticity\n" + valid_header +
                                   "subsection Domain\n  set Boundary = roller\nend\n";
/// An elastic square on rollers under a uniaxial pre-stress; Methods and Study to follow.
const std::string prestressed_roller_square =
    "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
    "subsection Domain\n  set Boundary = roller\nend\n"
    "subsection Equation elasticity\n  set Pre-stress = 0.001, 0, 0\nend\n";
/// valid_header and a method subsection of mfpm-corrected particles with `sweep` as its Sweep.
std::string swept_particles(const std::string& sweep, const std::string& top_level = "")
{
  return "set Output directory = results\nset Methods = p\n" + top_level +
         "subsection Method p\n  set Kind = mfpm-corrected\n  set Number of particles = 21\n"
         "  set Sweep = " +
         sweep + "\nend\n";
}
/// A transient run of valid_method on a fixed-free bar.
const std::string transient_header = valid_header + "set Study = transient\n"
                                                    "subsection Bar\n  set Right end = free\nend\n";

struct BadInput
{
  std::string name;
  std::string file;                 ///< the parameter file's name
  std::string content;              ///< its text; nothing is written if empty
  std::vector<std::string> message; ///< fragments the one-line message must contain
  std::string arguments = "";       ///< instead of the file name
};

std::ostream& operator<<(std::ostream& out, const BadInput& input)
{
  return out << input.name;
}

class BadInputTest : public RunTest, public ::testing::WithParamInterface<BadInput>
{
};

TEST_P(BadInputTest, OneLineNamingTheProblemExitCodeTwoAndNothingWritten)
{
  const BadInput& input = GetParam();
  if (!input.content.empty())
    write_text(work / input.file, input.content);
  // A file that exists in the output directory's parent only for the unwritable case.
  write_text(work / "a-file", "not a directory\n");
  const auto before = snapshot();

  const RunResult result = sphfem(input.arguments.empty() ? input.file : input.arguments);

  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(result.err.rfind("sphfem: error: " + input.file, 0), 0u) << result.err;
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  for (const auto& fragment : input.message)
    EXPECT_NE(result.err.find(fragment), std::string::npos)
        << "expected '" << fragment << "' in: " << result.err;
  EXPECT_EQ(snapshot(), before) << "a failed run must create or change no file";
}

INSTANTIATE_TEST_SUITE_P(
    ,
    BadInputTest,
    ::testing::Values(
        BadInput{"UnknownEntry",
                 "input.prm",
                 valid_header +
                     "subsection Method fem-p1\n  set Kind = fem\n  set Degre = 2\nend\n",
                 {"input.prm:5:", "unknown entry 'Method fem-p1/Degre'", "'Degree'"}},
        BadInput{"UnknownTopLevelEntry",
                 "input.prm",
                 valid_header + "set Output = x\n" + valid_method,
                 {"input.prm:3:", "unknown entry 'Output'", "'Output directory'"}},
        BadInput{"MisspelledSubsection",
                 "input.prm",
                 valid_header + valid_method + "subsection Bars\n  set Length = 2\nend\n",
                 {"input.prm:7:", "unknown subsection 'Bars'", "'Bar'"}},
        BadInput{"ValueOutsidePattern",
                 "input.prm",
                 valid_header +
                     "subsection Method fem-p1\n  set Kind = fem\n  set Degree = 9\nend\n",
                 {"input.prm:5:", "'Method fem-p1/Degree' = '9'", "[Integer range 1...8"}},
        BadInput{"UnknownMethodKind",
                 "input.prm",
                 valid_header + "subsection Method fem-p1\n  set Kind = galerkin\nend\n",
                 {"'Method fem-p1/Kind' = 'galerkin'",
                  "allowed: bspline, cspm, fem, fpm, mfpm, mfpm-corrected"}},
        BadInput{"LabelWithoutSubsection",
                 "input.prm",
                 "set Methods = fem-p1, fem-p2\n" + valid_method,
                 {"'fem-p2'", "no 'subsection Method fem-p2'"}},
        BadInput{"EmptyMethodList",
                 "input.prm",
                 "set Output directory = results\n",
                 {"'Methods' is empty"}},
        BadInput{"DuplicateLabel",
                 "input.prm",
                 "set Methods = fem-p1, fem-p1\n" + valid_method,
                 {"'fem-p1' is listed twice"}},
        BadInput{"ZeroLength",
                 "input.prm",
                 valid_header + valid_method + "subsection Bar\n  set Length = 0\nend\n",
                 {"input.prm:8:", "'Bar/Length' = '0'", "[Double > 0]"}},
        BadInput{"NegativeLength",
                 "input.prm",
                 valid_header + valid_method + "subsection Bar\n  set Length = -1\nend\n",
                 {"'Bar/Length' = '-1'", "[Double > 0]"}},
        BadInput{"NegativeStiffness",
                 "input.prm",
                 valid_header + valid_method + "subsection Bar\n  set Axial stiffness = -3\nend\n",
                 {"'Bar/Axial stiffness' = '-3'"}},
        BadInput{
            "ZeroElements",
            "input.prm",
            valid_header +
                "subsection Method fem-p1\n  set Kind = fem\n  set Number of elements = 0\nend\n",
            {"'Method fem-p1/Number of elements' = '0'", "[Integer range 1..."}},
        BadInput{
            "NegativeElements",
            "input.prm",
            valid_header +
                "subsection Method fem-p1\n  set Kind = fem\n  set Number of elements = -4\nend\n",
            {"'Method fem-p1/Number of elements' = '-4'"}},
        BadInput{"ZeroDegree",
                 "input.prm",
                 valid_header +
                     "subsection Method fem-p1\n  set Kind = fem\n  set Degree = 0\nend\n",
                 {"'Method fem-p1/Degree' = '0'", "[Integer range 1...8"}},
        BadInput{"SplineContinuityOfDegreeP",
                 "input.prm",
                 valid_header + "subsection Method fem-p1\n  set Kind = bspline\n  set Degree = "
                                "3\n  set Continuity = 3\nend\n",
                 {"'Continuity' = 3", "from 0 to 2"}},
        BadInput{"SplineOutlierRemovalOnC1Splines",
                 "input.prm",
                 valid_header + "subsection Method fem-p1\n  set Kind = bspline\n  set Degree = "
                                "3\n  set Continuity = 1\n  set Outlier removal = true\nend\n",
                 {"'Outlier removal' = true", "'Continuity' = 2"}},
        BadInput{"SplineTooFewElementsForTheEndConditions",
                 "input.prm",
                 valid_header + "subsection Method fem-p1\n  set Kind = bspline\n  set Degree = "
                                "5\n  set Outlier removal = true\n  set Number of elements = "
                                "4\nend\n",
                 {"'Number of elements' = 4", "too few functions for the end conditions"}},
        BadInput{"NoDirichletEnd",
                 "input.prm",
                 valid_header + valid_method +
                     "subsection Static problem\n  set Left condition = neumann\n"
                     "  set Right condition = neumann\nend\n",
                 {"'Static problem/Left condition'", "not unique", "dirichlet"}},
        BadInput{"ExpressionThatDoesNotParse",
                 "input.prm",
                 valid_header + valid_method +
                     "subsection Static problem\n  set Load = sin(pi*\nend\n",
                 {"'Static problem/Load' = 'sin(pi*'", "muparser"}},
        BadInput{"UnwritableOutputDirectory",
                 "input.prm",
                 "set Output directory = a-file/results\nset Methods = fem-p1\n" + valid_method,
                 {"'Output directory' = 'a-file/results'", "is a file, not a directory"}},
        BadInput{"UnbalancedSubsections",
                 "input.prm",
                 valid_header + "subsection Method fem-p1\n  set Kind = fem\n",
                 {"'subsection'", "'end'"}},
        BadInput{"MissingFile", "missing.prm", "", {"cannot open"}},
        BadInput{"UnknownExtension", "input.txt", valid_header + valid_method, {".prm or .json"}},
        BadInput{"JsonValueOutsidePattern",
                 "input.json",
                 R"({"Methods": "fem-p1", "Method fem-p1": {"Kind": "fem", "Degree": 12}})",
                 {"'Method fem-p1/Degree' = '12'", "[Integer range 1...8"}},
        BadInput{"JsonUnknownEntry",
                 "input.json",
                 R"({"Methods": "fem-p1", "Method fem-p1": {"Kind": "fem", "Degre": 1}})",
                 {"unknown entry or subsection 'Method fem-p1/Degre'", "'Degree'"}},
        BadInput{"JsonSyntax", "input.json", R"({"Methods": "fem-p1", )", {"not valid JSON"}},
        BadInput{"DoubleBelowTheSmallestNormal",
                 "input.prm",
                 valid_header + valid_method + "subsection Bar\n  set Length = 1e-308\nend\n",
                 {"input.prm:8:", "'Bar/Length' = '1e-308'", "[Double > 0]"}},
        BadInput{"UnrepresentableDoubleInADealIIPattern",
                 "input.prm",
                 valid_header + "subsection Method fem-p1\n  set Kind = fem\n  set Node "
                                "perturbation = 1e-320\nend\n",
                 {"input.prm:5:", "'Method fem-p1/Node perturbation' = '1e-320'",
                  "cannot be represented"}},
        BadInput{"DimensionOutOfRange",
                 "input.prm",
                 "set Dimension = 4\n" + valid_header + valid_method,
                 {"input.prm:1:", "'Dimension' = '4'", "[Integer range 1...3"}},
        BadInput{"BarOnlyConstructionInTwoDimensions",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header +
                     "subsection Method fem-p1\n  set Kind = mfpm-corrected\n  set Construction "
                     "= moment-corrected\nend\n",
                 {"subsection 'Method fem-p1'", "'Construction' = moment-corrected",
                  "on the bar only; in 2D and 3D use third-order"}},
        BadInput{"LShapeInOneDimension",
                 "input.prm",
                 valid_header + valid_method + "subsection Domain\n  set Shape = L-shape\nend\n",
                 {"'Domain/Shape' = 'L-shape'", "[Selection box ]"}},
        BadInput{"BoxEntryForABall",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header + valid_method +
                     "subsection Domain\n  set Shape = ball\n  set Edge lengths = 2, 1\nend\n",
                 {"'Domain/Edge lengths' = '2, 1' applies to a box only"}},
        BadInput{"UnknownBoundaryPart",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header + valid_method +
                     "subsection Domain\n  set Boundary = left: free, front: free\nend\n",
                 {"'Domain/Boundary'", "no part 'front'", "left, right, bottom, top"}},
        BadInput{"BarAndDomainBoth",
                 "input.prm",
                 valid_header + valid_method + "subsection Bar\n  set Length = 2\nend\n" +
                     "subsection Domain\n  set Edge lengths = 3\nend\n",
                 {"'Bar/Length'", "'Domain/Edge lengths'", "either in subsection 'Bar'"}},
        BadInput{
            "OddCellsOnAnLShape",
            "input.prm",
            "set Dimension = 2\n" + valid_header +
                "subsection Method fem-p1\n  set Kind = fem\n  set Number of elements = 7\nend\n"
                "subsection Domain\n  set Shape = L-shape\nend\n",
            {"subsection 'Method fem-p1'", "'Number of elements' = 7",
             "an L-shape needs an even number of cells"}},
        BadInput{"AllNeumannInTwoDimensions",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header + valid_method +
                     "subsection Static problem\n  set Boundary conditions = neumann\nend\n",
                 {"'Static problem/Boundary conditions'", "not unique", "dirichlet"}},
        BadInput{"GradientThatIsNotTheGradient",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header + valid_method +
                     "subsection Static problem\n  set Boundary conditions = right: neumann\n"
                     "  set Exact gradient = 0; 0\nend\n",
                 {"'Static problem/Exact gradient' is not the gradient of 'Static problem/Exact "
                  "solution'"}},
        BadInput{
            "MatchedOrderingWithoutExactShapes",
            "input.prm",
            "set Dimension = 2\n" + valid_header +
                "subsection Method fem-p1\n  set Kind = fem\n  set Number of elements = 4\nend\n"
                "subsection Domain\n  set Shape = L-shape\nend\n"
                "subsection Study spectrum\n  set Mode ordering = matched\nend\n",
            {"'Mode ordering' = matched needs the exact mode shapes", "use sorted"}},
        BadInput{"TimeStepRatioOfAnUnknownConfiguration",
                 "input.prm",
                 valid_header + valid_method +
                     "subsection Study spectrum\n  set Time step ratios = fem-p1 / fem-p2\nend\n",
                 {"'Time step ratios'", "'fem-p2' is not a configuration of 'Methods'"}},
        BadInput{"TimeStepRatioNotAPair",
                 "input.prm",
                 valid_header + valid_method +
                     "subsection Study spectrum\n  set Time step ratios = fem-p1\nend\n",
                 {"'Time step ratios'", "'fem-p1' is not a pair of configuration labels"}},
        BadInput{"ParticleSpacingLargerThanAnEdge",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "subsection Method cspm\n  set Kind = cspm\n  set Number of particles = 21\n"
                 "end\nsubsection Domain\n  set Edge lengths = 1, 0.02\nend\n",
                 {"subsection 'Method cspm'", "'Number of particles' = 21",
                  "spacing 0.05 is more than half of edge 2 of the box (0.02)",
                  "at least 76 particles"}},
        BadInput{"ParticleResolutionLargerThanAnEdge",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "set Study = convergence\n"
                 "subsection Method cspm\n  set Kind = cspm\n  set Number of particles = 101\n"
                 "end\nsubsection Domain\n  set Edge lengths = 1, 0.1\nend\n"
                 "subsection Study convergence\n  set Resolutions = 10, 20\nend\n",
                 {"subsection 'Study convergence'", "subsection 'Method cspm'",
                  "'Resolutions' = 10", "more than half of edge 2", "at least 16 particles"}},
        BadInput{"StabilityMapOfAnElementMethod",
                 "input.prm",
                 "set Dimension = 2\nset Study = stability-map\n" + valid_header + valid_method,
                 {"subsection 'Study stability-map'", "configuration 'fem-p1' (kind fem)",
                  "no entry 'Kernel'"}},
        BadInput{"StabilityMapOfASweepOfAnUntabulatedEntry",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "set Study = stability-map\n"
                 "subsection Method cspm\n  set Kind = cspm\n"
                 "  set Sweep = Kernel: cubic-spline, wendland-c2; Number of particles: 11, 13\n"
                 "end\n",
                 {"subsection 'Study stability-map'",
                  "configuration 'cspm[kernel=cubic-spline;number-of-particles=11]' sweeps "
                  "'Number of particles'",
                  "tabulates sweeps of 'Kernel', 'Smoothing length ratio' and 'Boundary "
                  "treatment' only"}},
        BadInput{"StabilityMapEntryOfTheListsBeforeSweeps",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "set Study = stability-map\n"
                 "subsection Study stability-map\n  set Kernels = cubic-spline\nend\n"
                 "subsection Method cspm\n  set Kind = cspm\nend\n",
                 {"input.prm", "Kernels"}},
        // FPM's five unknowns in 2D need five neighbours: the corner (0, 0) has three within
        // the support 2 h < 2 dx, and five from h just above dx on, (2, 0) and (0, 2) joining.
        BadInput{"SingularMomentMatrixInTwoDimensions",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = fpm\n"
                 "subsection Method fpm\n  set Kind = fpm\n  set Smoothing length ratio = "
                 "0.8\nend\n",
                 {"subsection 'Method fpm'", "particle 0 at (0, 0) with 3 neighbours",
                  "moment matrix singular", "a 'Smoothing length ratio' of 1.05 would do"}},
        BadInput{"EvenLatticeOnTheLShape",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "subsection Method cspm\n  set Kind = cspm\n  set Number of particles = "
                 "20\nend\nsubsection Domain\n  set Shape = L-shape\nend\n",
                 {"subsection 'Method cspm'", "'Number of particles' = 20",
                  "odd number of particles along each side"}},
        BadInput{"LatticeOnTheDiscWithoutRefinements",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "subsection Method cspm\n  set Kind = cspm\nend\nsubsection Domain\n  set "
                 "Shape = ball\nend\n",
                 {"subsection 'Method cspm'", "'Mesh resolution' = 0",
                  "the refinements of a ball must be given"}},
        BadInput{"LatticeOnTheDiscRefinedTooOften",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "subsection Method cspm\n  set Kind = cspm\n  set Mesh resolution = 11\nend\n"
                 "subsection Domain\n  set Shape = ball\nend\n",
                 {"subsection 'Method cspm'", "'Mesh resolution' = 11",
                  "a ball is refined at most 10 times"}},
        BadInput{"MirrorParticlesOnTheDisc",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = cspm\n"
                 "subsection Method cspm\n  set Kind = cspm\n  set Particle distribution = "
                 "mesh-nodes\n  set Mesh resolution = 2\n  set Boundary treatment = mirror\n"
                 "end\nsubsection Domain\n  set Shape = ball\nend\n",
                 {"'Boundary treatment' = mirror", "flat faces of a box"}},
        BadInput{"TransientEndTimeNotPositive",
                 "input.prm",
                 transient_header + "subsection Study transient\n  set End time = 0\nend\n" +
                     valid_method,
                 {"'End time'", "positive time"}},
        BadInput{"TransientTimeStepAboveTheCriticalOne",
                 "input.prm",
                 transient_header + "subsection Study transient\n  set Time step = 1.01\nend\n" +
                     valid_method,
                 {"'Time step'", "unstable above dt_crit", "'Allow unstable' = true"}},
        BadInput{"TransientAbsoluteTimeStepAboveTheCriticalOne",
                 "input.prm",
                 transient_header +
                     "subsection Study transient\n  set Time step unit = absolute\n"
                     "  set Time step = 0.5\nend\n" +
                     valid_method,
                 {"subsection 'Method fem-p1'", "above its dt_crit", "'Allow unstable' = true"}},
        BadInput{"TransientStationOutsideTheBar",
                 "input.prm",
                 transient_header + "subsection Study transient\n  set Stations = 0.5; 1.5\nend\n" +
                     valid_method,
                 {"'Stations'", "'1.5' lies outside the domain"}},
        BadInput{"TransientStepLoadOnAFixedFixedBar",
                 "input.prm",
                 valid_header + "set Study = transient\n" + valid_method,
                 {"'Load' = step-stress", "fixed at x = 0 and free elsewhere"}},
        BadInput{"TransientImpactOnAFixedFixedBar",
                 "input.prm",
                 valid_header +
                     "set Study = transient\nsubsection Study transient\n"
                     "  set Load = impact\nend\n" +
                     valid_method,
                 {"'Load' = impact", "fixed at x = 0 and free elsewhere"}},
        BadInput{"TransientInitialDisplacementNotAnExpression",
                 "input.prm",
                 valid_header +
                     "set Study = transient\nsubsection Study transient\n"
                     "  set Load = initial-value\n  set Initial displacement = "
                     "sin(pi * q)\nend\n" +
                     valid_method,
                 {"'Initial displacement'", "not a function of x"}},
        BadInput{"TransientExactDisplacementNotAnExpression",
                 "input.prm",
                 valid_header +
                     "set Study = transient\nsubsection Study transient\n"
                     "  set Load = initial-value\n  set Exact displacement = "
                     "cos(pi * s)\nend\n" +
                     valid_method,
                 {"'Exact displacement'", "not a function of x, t"}},
        BadInput{"PoissonsRatioOutsideTheStableRange",
                 "input.prm",
                 elastic_header +
                     "subsection Equation elasticity\n  set Poisson's ratio = 0.6\n"
                     "end\n" +
                     valid_method,
                 {"'Poisson's ratio' = 0.6", "-1 < nu < 0.5"}},
        BadInput{"PoissonsRatioOneHalfNeedsAMixedFormulation",
                 "input.prm",
                 elastic_header +
                     "subsection Equation elasticity\n  set Poisson's ratio = 0.5\n"
                     "end\n" +
                     valid_method,
                 {"'Poisson's ratio' = 0.5", "incompressible", "mixed formulation"}},
        BadInput{"PlaneStressInThreeDimensions",
                 "input.prm",
                 "set Dimension = 3\nset Equation = elasticity\n" + valid_header +
                     "subsection Equation elasticity\n  set Plane = stress\nend\n" + valid_method,
                 {"'Plane' = stress", "plane stress is a 2D idealisation"}},
        BadInput{"ElasticityInOneDimension",
                 "input.prm",
                 "set Equation = elasticity\n" + valid_header + valid_method,
                 {"'Equation' = elasticity", "a 1D elastic body is the bar"}},
        BadInput{"RollerOfTheScalarWave",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header +
                     "subsection Domain\n  set Boundary = left: roller\nend\n" + valid_method,
                 {"part 'left' is a roller", "the wave equation's field is a scalar"}},
        BadInput{"PeriodicFaceWithoutItsPair",
                 "input.prm",
                 elastic_header.substr(0, elastic_header.find("subsection Domain")) +
                     "subsection Domain\n  set Boundary = left: periodic, right: free\nend\n" +
                     valid_method,
                 {"part 'left' is periodic but its opposite face 'right' is free"}},
        BadInput{"PeriodicPerturbedParticles",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = p\n"
                 "subsection Domain\n  set Boundary = periodic\nend\n"
                 "subsection Method p\n  set Kind = cspm\n"
                 "  set Particle distribution = perturbed\nend\n",
                 {"part 'left' of 'Domain/Boundary' is periodic, which the particle kinds take "
                  "on a uniform lattice only, and 'Particle distribution' is perturbed"}},
        BadInput{"PeriodicEdgeWithinTwoKernelSupports",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = p\n"
                 "subsection Domain\n  set Boundary = left: periodic, right: periodic, bottom: "
                 "fixed, top: fixed\nend\n"
                 "subsection Method p\n  set Kind = cspm\n  set Number of particles = 5\n"
                 "  set Smoothing length ratio = 1.5\nend\n",
                 {"entry 'Number of particles' = 5: the periodic edge 1 of the box (1) is not "
                  "longer than two kernel supports (1.5 with 'Smoothing length ratio' 1.5)"}},
        BadInput{"SmoothingLengthRatioBeyondTheBody",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = p\n"
                 "subsection Method p\n  set Kind = cspm\n  set Number of particles = 11\n"
                 "  set Smoothing length ratio = 1e308\nend\n",
                 {"entry 'Smoothing length ratio' = 1e+308: the kernel's support, 2 smoothing "
                  "lengths, reaches more than ten times across the 10 particle spacings of the "
                  "body"}},
        BadInput{"DenseEigenproblemBeyondTheMachinesMemory",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = q1\n"
                 "subsection Study spectrum\n  set Eigen solver = dense\nend\n"
                 "subsection Method q1\n  set Kind = fem\n  set Number of elements = 400\n"
                 "end\n",
                 {"the dense eigenproblem of 'q1' has 159201 unknowns and needs",
                  "GiB, more than this machine's",
                  "set 'Eigen solver = arpack' in 'subsection Study spectrum'"}},
        BadInput{"PeriodicBall",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header +
                     "subsection Domain\n  set Shape = ball\n  set Boundary = periodic\nend\n" +
                     valid_method,
                 {"periodic identifies opposite faces of a box"}},
        BadInput{"ElasticStaticProblemWithRigidModes",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Study = static\n" +
                     valid_header +
                     "subsection Domain\n  set Boundary = free\nend\n"
                     "subsection Static problem\n  set Boundary conditions = neumann\nend\n" +
                     valid_method,
                 {"'Static problem/Boundary conditions' leaves the body 3 rigid-body motion"}},
        BadInput{"TractionOnAFixedFace",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Study = static\n" +
                     valid_header +
                     "subsection Static problem\n  set Boundary conditions = right: neumann\n"
                     "end\n" +
                     valid_method,
                 {"part 'right' carries a traction", "'Domain/Boundary' fixes it"}},
        BadInput{"VectorExpressionWithTooFewComponents",
                 "input.prm",
                 elastic_header + "subsection Static problem\n  set Exact solution = x\nend\n" +
                     valid_method,
                 {"'Static problem/Exact solution' = 'x' has 1 expressions, not 2"}},
        BadInput{"ElasticLoadNotTheDivergenceOfTheStress",
                 "input.prm",
                 elastic_header +
                     "subsection Static problem\n  set Exact solution = x^2; 0\n"
                     "  set Exact gradient = 2*x; 0; 0; 0\n  set Load = 0; 0\nend\n" +
                     valid_method,
                 {"'Static problem/Load' is not -div sigma of 'Static problem/Exact gradient'"}},
        BadInput{"ElasticMaterialWithTheWaveEquation",
                 "input.prm",
                 "set Dimension = 2\n" + valid_header +
                     "subsection Equation elasticity\n  set Young's modulus = 3\nend\n" +
                     valid_method,
                 {"'Equation elasticity/Young's modulus' belongs to the elasticity equation",
                  "'Equation' is wave"}},
        BadInput{"TensionWithElasticity",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\n" + valid_header +
                     "subsection Domain\n  set Boundary = roller\n  set Tension = 2\nend\n" +
                     valid_method,
                 {"'Domain/Tension' = 2 is the wave equation's material"}},
        BadInput{"ParticleStaticProblemWithElasticity",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
                 "set Study = static\nset Methods = c\nsubsection Method c\n  set Kind = cspm\n"
                 "end\n",
                 {"subsection 'Method c'", "the particle kinds give spectra only"}},
        BadInput{"HourglassControlOnTheNonNestedForm",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
                 "set Methods = b\nsubsection Domain\n  set Boundary = roller\nend\n"
                 "subsection Method b\n  set Kind = sph-brookshaw\n  set Elastic form = "
                 "non-nested\n  set Hourglass control = 0.1\nend\n",
                 {"subsection 'Method b'", "entry 'Hourglass control' = 0.1",
                  "the non-nested form has no zero-energy modes"}},
        BadInput{"DirectFormOnAKindWithoutSecondDerivatives",
                 "input.prm",
                 elastic_header + "set Methods = c\nsubsection Method c\n  set Kind = "
                                  "sph-classical\n  set Elastic form = direct\nend\n",
                 {"subsection 'Method c'", "entry 'Elastic form' = direct", "classical SPH",
                  "solves none"}},
        BadInput{"DirectFormWhoseTractionRowsAreSingular",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
                 "set Methods = r\nsubsection Domain\n  set Edge lengths = 2, 0.5\n"
                 "  set Boundary = left: periodic, right: periodic, bottom: free, top: free\nend\n"
                 "subsection Method r\n  set Kind = rkpm\n  set Number of particles = 25\n"
                 "  set Smoothing length ratio = 2\n  set Elastic form = direct\nend\n",
                 {"subsection 'Method r'", "traction rows sigma . n = 0 do not determine the 96",
                  "RKPM (quadratic basis)", "'Smoothing length ratio' 2"}},
        BadInput{"PrestressOnTheNonNestedForm",
                 "input.prm",
                 prestressed_roller_square +
                     "set Methods = b\nsubsection Method b\n  set Kind = "
                     "sph-brookshaw\n  set Elastic form = non-nested\nend\n",
                 {"subsection 'Method b'", "kind 'sph-brookshaw' has no linearisation about the "
                                           "pre-stress of entry 'Pre-stress'"}},
        BadInput{"PrestressInAStaticStudy",
                 "input.prm",
                 prestressed_roller_square +
                     "set Study = static\nset Methods = c\n"
                     "subsection Method c\n  set Kind = sph-classical\nend\n",
                 {"subsection 'Study static'", "the study computes no spectrum"}},
        BadInput{"JaumannRateOnTheTotalLagrangianForm",
                 "input.prm",
                 prestressed_roller_square + "set Methods = c\nsubsection Method c\n  set Kind = "
                                             "sph-classical\n  set Stress rate = jaumann\nend\n",
                 {"subsection 'Method c'", "entry 'Stress rate' = jaumann",
                  "set 'Lagrangian form = updated'"}},
        BadInput{"UpdatedLagrangianOnTheCorrectedGradient",
                 "input.prm",
                 prestressed_roller_square + "set Methods = c\nsubsection Method c\n  set Kind = "
                                             "cspm\n  set Lagrangian form = updated\nend\n",
                 {"subsection 'Method c'", "entry 'Lagrangian form' = updated is linearised",
                  "CSPM (Bonet-Lok corrected) gradient"}},
        BadInput{"ArtificialStressOnTheTotalForm",
                 "input.prm",
                 prestressed_roller_square + "set Methods = c\nsubsection Method c\n  set Kind = "
                                             "sph-classical\n  set Artificial stress = 0.3\nend\n",
                 {"subsection 'Method c'", "entry 'Artificial stress' = 0.3",
                  "set 'Lagrangian form = updated'"}},
        BadInput{"UpdatedLagrangianOnAScalarField",
                 "input.prm",
                 "set Dimension = 2\nset Output directory = results\nset Methods = c\n"
                 "subsection Method c\n  set Kind = sph-classical\n  set Lagrangian form = "
                 "updated\nend\n",
                 {"subsection 'Method c'", "entry 'Lagrangian form'", "has a scalar field"}},
        BadInput{"PrestressPullingOnAFreeFace",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
                 "set Methods = c\nsubsection Domain\n  set Boundary = free\nend\n"
                 "subsection Equation elasticity\n  set Pre-stress = 0.001, 0, 0\nend\n"
                 "subsection Method c\n  set Kind = sph-classical\nend\n",
                 {"entry 'Pre-stress'", "part 'left' of 'Domain/Boundary' is free",
                  "sigma_xx = 0.001", "not be an equilibrium"}},
        BadInput{"PrestressThatBuckles",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
                 "set Methods = c\nsubsection Domain\n  set Boundary = roller\nend\n"
                 "subsection Equation elasticity\n  set Pre-stress = 0, -0.5, 0\nend\n"
                 "subsection Method c\n  set Kind = sph-classical\nend\n",
                 {"entry 'Pre-stress' = 0, -0.5, 0", "compresses beyond mu = 0.384615", "buckles"}},
        BadInput{"PrestressWithTooFewComponents",
                 "input.prm",
                 "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
                 "set Methods = c\nsubsection Domain\n  set Boundary = roller\nend\n"
                 "subsection Equation elasticity\n  set Pre-stress = 0.001, 0\nend\n"
                 "subsection Method c\n  set Kind = sph-classical\nend\n",
                 {"entry 'Pre-stress' = 0.001, 0", "give the 3 components xx, yy, xy"}},
        BadInput{
            "PrestressMapOfTheNonNestedForm",
            "input.prm",
            "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
            "set Study = stability-map\nset Methods = b\nsubsection Domain\n  set Boundary "
            "= periodic\nend\nsubsection Study stability-map\n  set Pre-stresses = "
            "0.001\nend\nsubsection Method b\n  set Kind = sph-brookshaw\n  set Elastic "
            "form = non-nested\nend\n",
            {"subsection 'Study stability-map'", "entry 'Pre-stresses'",
             "configuration 'b' (kind sph-brookshaw) has no linearisation about a pre-stress"}},
        BadInput{"SweptEntryThatDoesNotExist",
                 "input.prm",
                 swept_particles("Kernal: cubic-spline"),
                 {"subsection 'Method p'", "entry 'Sweep'",
                  "'Kernal' is not an entry of kind 'mfpm-corrected'", "'Kernel'"}},
        BadInput{"SweepWithAnEmptyValueList",
                 "input.prm",
                 swept_particles("Smoothing length ratio: "),
                 {"'Smoothing length ratio': the list of values is empty"}},
        BadInput{"SweepLargerThanTheLimit",
                 "input.prm",
                 swept_particles("Smoothing length ratio: 2, 3; Kernel: cubic-spline, "
                                 "wendland-c2",
                                 "set Maximum configurations = 3\n"),
                 {"expand into 4 method configurations",
                  "more than entry 'Maximum configurations' = 3"}},
        BadInput{"SweepOfOneEntryTwice",
                 "input.prm",
                 swept_particles("Kernel: cubic-spline; Kernel: wendland-c2"),
                 {"'Kernel': is swept twice"}},
        BadInput{"SweepWhoseLabelsCollide",
                 "input.prm",
                 swept_particles("Smoothing length ratio: 2, 3, 2"),
                 {"value '2' is listed twice", "would have one label"}},
        BadInput{"SweepWhoseNamesCollide",
                 "input.prm",
                 swept_particles("Smoothing length ratio as h: 2; Kernel as h: cubic-spline"),
                 {"'h', is that of another swept entry"}},
        BadInput{"SweptValueOutsideThePattern",
                 "input.prm",
                 swept_particles("Kernel: cubic-spline, cubic"),
                 {"'Kernel': value 'cubic' is not allowed", "wendland-c2"}},
        BadInput{"SweepOfTheKind",
                 "input.prm",
                 swept_particles("Kind: fem, mfpm"),
                 {"'Kind': cannot be swept", "one label per kind"}},
        BadInput{"TransientOutputTimeAfterTheEnd",
                 "input.prm",
                 transient_header +
                     "subsection Study transient\n  set End time = 2\n"
                     "  set Output times = 0, 3\nend\n" +
                     valid_method,
                 {"'Output times'", "3 is not within the run"}}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return info.param.name; });
} // namespace
} // namespace sphfem::testing
