#include <sphfem/output/gnuplot_script.h>

#include <sstream>

namespace sphfem
{
GnuplotScript::GnuplotScript(std::string name, std::string title)
  : script_name(std::move(name))
  , title(std::move(title))
{
}

GnuplotScript& GnuplotScript::set(const std::string& line)
{
  settings.push_back(line);
  return *this;
}

GnuplotScript& GnuplotScript::curve(const std::string& data,
                                    const std::string& using_columns,
                                    const std::string& style,
                                    const std::string& curve_title)
{
  curves.push_back("'" + data + "' using " + using_columns + " " + style + " title \"" +
                   curve_title + "\"");
  return *this;
}

GnuplotScript& GnuplotScript::curve_of_rows(const std::string& data,
                                            const std::size_t first,
                                            const std::size_t last,
                                            const std::string& using_columns,
                                            const std::string& style,
                                            const std::string& curve_title)
{
  curves.push_back("'" + data + "' every ::" + std::to_string(first) + "::" + std::to_string(last) +
                   " using " + using_columns + " " + style + " title \"" + curve_title + "\"");
  return *this;
}

GnuplotScript& GnuplotScript::function(const std::string& expression,
                                       const std::string& style,
                                       const std::string& curve_title)
{
  curves.push_back(expression + " " + style + " title \"" + curve_title + "\"");
  return *this;
}

std::string
GnuplotScript::rows_of(const std::string& method, const std::string& x, const std::string& y)
{
  return "\"" + x + "\":(strcol(\"method\") eq \"" + method + "\" ? " + y + " : 1/0)";
}

std::string GnuplotScript::str() const
{
  std::ostringstream out;
  out << "# Written by sphfem; restyle freely, then run: gnuplot " << file_name() << "\n"
      << "set datafile separator comma\n"
      << "set title \"" << title << "\" noenhanced\n"
      << "set key below center horizontal noenhanced\n"
      << "set grid\n"
      // gnuplot's eight colours repeat from the ninth curve on: four more, dashed.
      << "set linetype 9 linecolor rgb \"#a0522d\" dashtype 2\n"
      << "set linetype 10 linecolor rgb \"#d81b60\" dashtype 2\n"
      << "set linetype 11 linecolor rgb \"#808000\" dashtype 2\n"
      << "set linetype 12 linecolor rgb \"#00a0a0\" dashtype 2\n"
      << "set linetype cycle 12\n";
  for (const auto& line : settings)
    out << line << "\n";
  // Labels are plain text: method labels and omega_h carry underscores.
  out << "\nset terminal svg size 960,600 dynamic noenhanced font \"sans,12\"\n"
      << "set output '" << script_name << ".svg'\n"
      << "plot \\\n";
  for (std::size_t i = 0; i < curves.size(); ++i)
    out << "  " << curves[i] << (i + 1 < curves.size() ? ", \\\n" : "\n");
  out << "\nset terminal pngcairo size 960,600 noenhanced font \"sans,11\"\n"
      << "set output '" << script_name << ".png'\n"
      << "replot\n";
  return out.str();
}
} // namespace sphfem
