#include "sim/engine/expression.hpp"

#include <muParser.h>

#include <cmath>

namespace shoal {

TimeExpression::TimeExpression(const std::string& text)
    : text_(text), t_(std::make_unique<double>(0.0)), parser_(std::make_unique<mu::Parser>()) {
    try {
        parser_->DefineVar("t", t_.get());
        parser_->DefineConst("pi", M_PI);
        parser_->SetExpr(text);
        parser_->Eval();  // parses now, so that errors surface where the text is given
    } catch (const mu::Parser::exception_type& e) {
        throw std::invalid_argument("cannot parse \"" + text + "\": " + e.GetMsg());
    }
}

TimeExpression::TimeExpression(TimeExpression&&) noexcept = default;
TimeExpression& TimeExpression::operator=(TimeExpression&&) noexcept = default;
TimeExpression::~TimeExpression() = default;

double TimeExpression::operator()(double t) const {
    *t_ = t;
    try {
        return parser_->Eval();
    } catch (const mu::Parser::exception_type& e) {
        throw std::runtime_error("'" + text_ + "': " + e.GetMsg());
    }
}

PlaceExpression::PlaceExpression(const std::string& text)
    : text_(text), vars_(new double[4]{0, 0, 0, 0}), parser_(std::make_unique<mu::Parser>()) {
    try {
        parser_->DefineVar("t", &vars_[0]);
        parser_->DefineVar("x", &vars_[1]);
        parser_->DefineVar("y", &vars_[2]);
        parser_->DefineVar("z", &vars_[3]);
        parser_->DefineConst("pi", M_PI);
        parser_->SetExpr(text);
        parser_->Eval();
    } catch (const mu::Parser::exception_type& e) {
        throw std::invalid_argument("cannot parse \"" + text + "\": " + e.GetMsg());
    }
}

PlaceExpression::PlaceExpression(PlaceExpression&&) noexcept = default;
PlaceExpression& PlaceExpression::operator=(PlaceExpression&&) noexcept = default;
PlaceExpression::~PlaceExpression() = default;

double PlaceExpression::operator()(double t, double x, double y, double z) const {
    vars_[0] = t;
    vars_[1] = x;
    vars_[2] = y;
    vars_[3] = z;
    try {
        return parser_->Eval();
    } catch (const mu::Parser::exception_type& e) {
        throw std::runtime_error("'" + text_ + "': " + e.GetMsg());
    }
}

}  // namespace shoal
