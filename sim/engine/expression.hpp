// Compiled muparser expressions: of t (operators type disturbances and delays as text), and of
// t, x, y, z (a current field).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace mu {
class Parser;
}

namespace shoal {

class TimeExpression {
  public:
    // Throws std::invalid_argument with muparser's message when the text does not parse.
    explicit TimeExpression(const std::string& text);
    TimeExpression(TimeExpression&&) noexcept;
    TimeExpression& operator=(TimeExpression&&) noexcept;
    ~TimeExpression();

    double operator()(double t) const;  // throws std::runtime_error if muparser fails
    const std::string& text() const { return text_; }

  private:
    std::string text_;
    std::unique_ptr<double> t_;  // muparser binds the variable by address
    std::unique_ptr<mu::Parser> parser_;
};

// An expression of time and place: t (s) and the earth-frame x, y, z (m, NED). One compiled
// parser binds its variables by address, so one object is for one thread at a time.
class PlaceExpression {
  public:
    explicit PlaceExpression(const std::string& text);  // throws std::invalid_argument
    PlaceExpression(PlaceExpression&&) noexcept;
    PlaceExpression& operator=(PlaceExpression&&) noexcept;
    ~PlaceExpression();

    double operator()(double t, double x, double y, double z) const;  // throws std::runtime_error
    const std::string& text() const { return text_; }

  private:
    std::string text_;
    std::unique_ptr<double[]> vars_;  // t x y z
    std::unique_ptr<mu::Parser> parser_;
};

}  // namespace shoal
