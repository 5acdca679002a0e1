// A compiled muparser expression of t (operators type disturbances and delays as text).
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

}  // namespace shoal
