#include "ui/node_item.hpp"

#include <QPainter>
#include <QStyleOptionGraphicsItem>
#include <algorithm>

#include "ui/performance_panel.hpp"
#include "ui/port_item.hpp"
#include "ui/theme.hpp"
#include "ui/wire_item.hpp"

namespace fg::ui {
namespace {
constexpr double kHeader = 34.0, kRow = 20.0, kCorner = 5.0;

QColor category_colour(const QString& category) {
  if (category == "Load") return QColor(70, 110, 150);
  if (category == "Retarget") return QColor(120, 90, 150);
  if (category == "Output") return QColor(150, 100, 60);
  return QColor(85, 100, 105);
}
}  // namespace

NodeItem::NodeItem(const graph::Graph& graph, graph::NodeId id) : id_(id) {
  setFlags(ItemIsMovable | ItemIsSelectable | ItemSendsScenePositionChanges);
  setAcceptHoverEvents(true);
  const auto node = graph.node(id);
  name_ = QString::fromStdString(graph.name(id));
  type_name_ = QString::fromStdString(node->type_info().name);
  category_ = QString::fromStdString(node->type_info().category);
  enabled_ = graph.enabled(id);
  state_ = graph.state(id);
  error_ = QString::fromStdString(graph.error(id));
  cook_ = graph.cook_stats(id);
  setToolTip(type_name_ + (node->type_info().doc.empty()
                               ? QString()
                               : "\n" + QString::fromStdString(node->type_info().doc)));
  double y = kHeader + kRow / 2;
  for (const graph::PortSpec& p : node->inputs()) {
    auto* port = new PortItem(this, p.name, p.type, true, p.doc);
    port->setPos(0, y);
    inputs_.push_back(port);
    y += kRow;
  }
  y = kHeader + kRow / 2;
  for (const graph::PortSpec& p : node->outputs()) {
    auto* port = new PortItem(this, p.name, p.type, false, p.doc);
    port->setPos(kWidth, y);
    outputs_.push_back(port);
    y += kRow;
  }
  if (auto xy = graph.position(id)) setPos((*xy)[0], (*xy)[1]);
}

double NodeItem::height() const {
  return kHeader +
         kRow * static_cast<double>(
                    std::max<std::size_t>({inputs_.size(), outputs_.size(), std::size_t{1}})) +
         4;
}

QRectF NodeItem::boundingRect() const {
  return QRectF(-2, -2, kWidth + 4, height() + 4);
}

QRectF NodeItem::badge_rect() const {
  return QRectF(kWidth - 22, 6, 14, 14);
}

PortItem* NodeItem::port(const std::string& name, bool is_input) const {
  for (PortItem* p : is_input ? inputs_ : outputs_)
    if (p->name() == name) return p;
  return nullptr;
}

void NodeItem::paint(QPainter* painter, const QStyleOptionGraphicsItem* option, QWidget*) {
  painter->setRenderHint(QPainter::Antialiasing);
  const QRectF body(0, 0, kWidth, height());
  painter->setOpacity(enabled_ ? 1.0 : 0.55);
  painter->setPen(Qt::NoPen);
  painter->setBrush(QColor(58, 58, 58));
  painter->drawRoundedRect(body, kCorner, kCorner);
  // Header.
  QPainterPath header;
  header.addRoundedRect(QRectF(0, 0, kWidth, kHeader), kCorner, kCorner);
  painter->setBrush(category_colour(category_));
  painter->drawPath(header);
  painter->setPen(QColor(235, 235, 235));
  QFont bold = painter->font();
  bold.setBold(true);
  painter->setFont(bold);
  painter->drawText(QRectF(8, 2, kWidth - 34, 18), Qt::AlignLeft | Qt::AlignVCenter, name_);
  QFont small = painter->font();
  small.setBold(false);
  small.setPointSizeF(small.pointSizeF() * 0.85);
  painter->setFont(small);
  painter->setPen(QColor(200, 200, 200));
  painter->drawText(QRectF(8, 17, kWidth - 16, 15), Qt::AlignLeft | Qt::AlignVCenter,
                    enabled_ ? type_name_ : type_name_ + "  (bypassed)");
  if (const QString cost = cook_label(); !cost.isEmpty() && enabled_) {
    painter->setPen(QColor(225, 225, 160));
    painter->drawText(QRectF(8, 17, kWidth - 14, 15), Qt::AlignRight | Qt::AlignVCenter, cost);
  }
  // Port labels.
  painter->setPen(QColor(190, 190, 190));
  for (PortItem* p : inputs_)
    painter->drawText(QRectF(10, p->y() - kRow / 2, kWidth / 2, kRow),
                      Qt::AlignLeft | Qt::AlignVCenter, QString::fromStdString(p->name()));
  for (PortItem* p : outputs_)
    painter->drawText(QRectF(kWidth / 2 - 10, p->y() - kRow / 2, kWidth / 2, kRow),
                      Qt::AlignRight | Qt::AlignVCenter, QString::fromStdString(p->name()));
  // State badge; a running node shows its progress as an arc.
  painter->setOpacity(1.0);
  const QRectF badge = badge_rect();
  painter->setPen(QPen(QColor(25, 25, 25), 1.2));
  painter->setBrush(state_colour(state_));
  painter->drawEllipse(badge);
  if (state_ == graph::NodeState::Computing && progress_ > 0) {
    painter->setPen(QPen(QColor(240, 240, 240), 2.5));
    painter->setBrush(Qt::NoBrush);
    painter->drawArc(badge.adjusted(-3, -3, 3, 3), 90 * 16,
                     -static_cast<int>(progress_ * 360 * 16));
  }
  // Outline: selection or failure.
  painter->setBrush(Qt::NoBrush);
  if (option->state & QStyle::State_Selected)
    painter->setPen(QPen(QColor(255, 200, 60), 2.0));
  else if (state_ == graph::NodeState::Failed)
    painter->setPen(QPen(state_colour(state_), 1.5));
  else
    painter->setPen(QPen(QColor(25, 25, 25), 1.0));
  painter->drawRoundedRect(body, kCorner, kCorner);
}

void NodeItem::set_name(const QString& name) {
  name_ = name;
  update();
}

void NodeItem::set_enabled(bool enabled) {
  enabled_ = enabled;
  update();
}

void NodeItem::set_state(graph::NodeState state, const QString& error) {
  state_ = state;
  error_ = state == graph::NodeState::Failed ? error : QString();
  if (state != graph::NodeState::Computing) progress_ = 0;
  // The whole box carries the badge's text, so hovering anywhere on a failed node shows why.
  setToolTip(badge_tooltip());
  update();
}

void NodeItem::set_cook(const graph::CookStats& stats) {
  cook_ = stats;
  setToolTip(badge_tooltip());
  update();
}

QString NodeItem::cook_label() const {
  return cook_text(cook_);
}

void NodeItem::set_progress(double fraction) {
  progress_ = std::clamp(fraction, 0.0, 1.0);
  update(badge_rect().adjusted(-4, -4, 4, 4));
}

QString NodeItem::badge_tooltip() const {
  const QString cost = cook_.cooks == 0
                           ? QString()
                           : QString("\nlast cook %1, outputs %2, %3 cooks%4")
                                 .arg(duration_text(cook_.cook_ms), bytes_text(cook_.output_bytes))
                                 .arg(cook_.cooks)
                                 .arg(cook_.cached ? " (then found in the cache)" : "");
  switch (state_) {
    case graph::NodeState::Clean:
      return name_ + ": cached" + cost;
    case graph::NodeState::Dirty:
      return name_ + ": dirty (will compute)";
    case graph::NodeState::Computing:
      return name_ + QString(": running %1%").arg(static_cast<int>(progress_ * 100));
    case graph::NodeState::Failed:
      return name_ + ": error: " + error_ + cost;
  }
  return name_;
}

void NodeItem::detach(WireItem* wire) {
  std::erase(wires_, wire);
}

QVariant NodeItem::itemChange(GraphicsItemChange change, const QVariant& value) {
  if (change == ItemScenePositionHasChanged)
    for (WireItem* w : wires_) w->update_path();
  return QGraphicsItem::itemChange(change, value);
}

}  // namespace fg::ui
